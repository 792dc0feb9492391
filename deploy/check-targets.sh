#!/usr/bin/env bash
# `cargo check` of `signrt` (library and the `signrt` binary: play, bench) for the kiosk boards:
# Raspberry Pi OS 64-bit (aarch64-unknown-linux-gnu) and 32-bit (armv7-unknown-linux-gnueabihf).
# Checking needs only the Rust std for the target, not a cross linker or the board's libraries
# (miniquad loads libGL/libEGL/libX11 at run time). The kiosk build leaves out the `video`
# feature (`--out x.mp4`): its openh264 is C++ built by a build script, which would need the
# board's C++ cross compiler; a kiosk shows the signing, it does not export it. Skips a target
# whose std rustup cannot install, with a message.
# The cross build of docs/kiosks.md uses the same features.
KIOSK_FEATURES="render,export,cli,bench"
exec bash "$(dirname "$0")/../.ci/cargo-check-targets.sh" signrt \
  aarch64-unknown-linux-gnu armv7-unknown-linux-gnueabihf \
  -- --no-default-features --features "$KIOSK_FEATURES"
