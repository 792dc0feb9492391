#!/usr/bin/env bash
# usage: .ci/cargo-check-targets.sh PACKAGE TARGET... [-- CARGO_ARGS...]
# `cargo check -p PACKAGE --target TARGET CARGO_ARGS...` for each target: checking needs only the
# Rust std for the target (rustup installs it), not its C toolchain or system libraries (linking
# does; so does C/C++ code built by a build script, which is why callers pass features that leave
# it out). If a target's std cannot be installed (rustup offline or absent), say so and skip it
# rather than fail. Exit status 1 if any check that ran failed.
set -uo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: $0 PACKAGE TARGET... [-- CARGO_ARGS...]" >&2; exit 2; }
pkg="$1"; shift
targets=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do targets+=("$1"); shift; done
[ $# -gt 0 ] && shift
extra=("$@")
status=0
for t in "${targets[@]}"; do
  if ! rustup target list --installed 2>/dev/null | grep -qx "$t"; then
    if ! rustup target add "$t" >/dev/null 2>&1; then
      echo "skipped: cargo check -p $pkg --target $t (rustup could not install the target std)"
      continue
    fi
  fi
  if cargo check -q -p "$pkg" --target "$t" "${extra[@]}"; then
    echo "ok: cargo check -p $pkg --target $t ${extra[*]}"
  else
    echo "FAILED: cargo check -p $pkg --target $t ${extra[*]}"
    status=1
  fi
done
exit $status
