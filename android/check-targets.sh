#!/usr/bin/env bash
# `cargo check` of the phone app for the two Android ABIs it ships (arm64-v8a, armeabi-v7a).
# Checking needs only the Rust std for the target, not the NDK (linking does). If the target
# cannot be installed (rustup offline or absent), say so and skip rather than fail.
set -uo pipefail
cd "$(dirname "$0")/.."
status=0
for t in aarch64-linux-android armv7-linux-androideabi; do
  if ! rustup target list --installed 2>/dev/null | grep -qx "$t"; then
    if ! rustup target add "$t" >/dev/null 2>&1; then
      echo "skipped: cargo check --target $t (rustup could not install the target std)"
      continue
    fi
  fi
  if cargo check -q -p signrt-android --target "$t"; then
    echo "ok: cargo check -p signrt-android --target $t"
  else
    echo "FAILED: cargo check -p signrt-android --target $t"
    status=1
  fi
done
exit $status
