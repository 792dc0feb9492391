#!/usr/bin/env bash
# `cargo check` of `signrt` (library and the `signrt` binary: play, bench) for the kiosk boards:
# Raspberry Pi OS 64-bit (aarch64-unknown-linux-gnu) and 32-bit (armv7-unknown-linux-gnueabihf).
# Checking needs only the Rust std for the target, not a cross linker or the board's libraries
# (miniquad loads libGL/libEGL/libX11 at run time). Skips a target whose std rustup cannot
# install, with a message.
exec bash "$(dirname "$0")/../.ci/cargo-check-targets.sh" signrt \
  aarch64-unknown-linux-gnu armv7-unknown-linux-gnueabihf
