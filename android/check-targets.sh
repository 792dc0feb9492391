#!/usr/bin/env bash
# `cargo check` of the phone app for the two Android ABIs it ships (arm64-v8a, armeabi-v7a).
# Checking needs only the Rust std for the target, not the NDK (linking does). If the target
# cannot be installed (rustup offline or absent), say so and skip rather than fail.
exec bash "$(dirname "$0")/../.ci/cargo-check-targets.sh" signrt-android \
  aarch64-linux-android armv7-linux-androideabi
