#!/usr/bin/env bash
# Runs the fuzz targets (cargo-fuzz, nightly), one after the other, and prints one line per target:
# executions, libFuzzer's coverage (cov: edges, ft: features), corpus size, and what it found.
#
#   fuzz/run.sh [--seconds S | --runs N] [--keep] [TARGET...]
#
#   --seconds S   run each target for S seconds (default 25): what .ci/run does
#   --runs N      run each target for N executions (the campaign: --runs 10000000)
#   --keep        copy every input that failed (crash, hang over 1 s, more than 512 MB) into
#                 tests/fuzz-regressions/<target>/, where `cargo test` replays it
#   TARGET        default: every target in fuzz/fuzz_targets/
#
# Without nightly it says `skipped: …` and exits 0; cargo-fuzz is installed from crates.io when
# missing. Seeds are made first from the assets and ../shared/data (fuzz/seeds/, not committed);
# what the fuzzer adds goes to fuzz/corpus/<target>/ and its logs to fuzz/logs/. Exits 1 when a
# target found anything. Environment: FUZZ_TARGET_DIR (cargo-fuzz's target folder, default
# fuzz/target), FUZZ_NICE (a niceness for the runs, default 0).
set -uo pipefail
cd "$(dirname "$0")/.."

seconds=25
runs=""
keep=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ ${#targets[@]} -eq 0 ]; then
  for f in fuzz/fuzz_targets/*.rs; do targets+=("$(basename "$f" .rs)"); done
fi

if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "skipped: fuzzing: no nightly toolchain (rustup toolchain install nightly)"
  exit 0
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  echo "fuzzing: installing cargo-fuzz from crates.io"
  if ! cargo install cargo-fuzz --locked >/dev/null 2>&1; then
    echo "skipped: fuzzing: cargo-fuzz could not be installed"
    exit 0
  fi
fi

# Per target: the token dictionary and the longest input (seeds above it are cut there).
dict_of() {
  case "$1" in
    archive|entries) echo fuzz/dict/archive.dict ;;
    text) echo fuzz/dict/text.dict ;;
    bvh) echo fuzz/dict/bvh.dict ;;
    pose) echo fuzz/dict/pose.dict ;;
    description|dictionary) echo fuzz/dict/toml.dict ;;
    draft) echo fuzz/dict/draft.dict ;;
  esac
}
max_len_of() {
  case "$1" in
    archive|entries) echo 24576 ;;
    pose) echo 65536 ;;
    text|draft) echo 2048 ;;
    *) echo 32768 ;;
  esac
}

target_dir="${FUZZ_TARGET_DIR:-fuzz/target}"
nice_level="${FUZZ_NICE:-0}"
mkdir -p fuzz/logs
echo "fuzzing: making seeds (fuzz/seeds/)"
if ! cargo run -q --release -p signrt-tests --example fuzz_seeds -- fuzz/seeds; then
  echo "fuzzing: could not make the seeds"
  exit 1
fi
echo "fuzzing: building the targets"
if ! (cd fuzz && cargo +nightly fuzz build -s none --target-dir "$target_dir" >../fuzz/logs/build.log 2>&1); then
  echo "fuzzing: the targets do not build (fuzz/logs/build.log):"
  tail -20 fuzz/logs/build.log
  exit 1
fi
bin_dir="$target_dir/x86_64-unknown-linux-gnu/release"
case "$target_dir" in /*) ;; *) bin_dir="fuzz/$bin_dir" ;; esac

found=0
printf '%-12s %12s %8s %8s %8s  %s\n' target execs cov ft corpus result
for t in "${targets[@]}"; do
  rm -rf "fuzz/artifacts/$t"
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  limit="-max_total_time=$seconds"
  [ -n "$runs" ] && limit="-runs=$runs"
  log="fuzz/logs/$t.log"
  nice -n "$nice_level" "$bin_dir/$t" "fuzz/corpus/$t" "fuzz/seeds/$t" \
    "$limit" -timeout=1 -rss_limit_mb=512 -max_len="$(max_len_of "$t")" \
    -dict="$(dict_of "$t")" -artifact_prefix="fuzz/artifacts/$t/" \
    -print_final_stats=1 >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  status=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$status" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*')
  ft=$(echo "$status" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*')
  corp=$(echo "$status" | grep -o 'corp: [0-9]*' | grep -o '[0-9]*')
  artifacts=$(find "fuzz/artifacts/$t" -type f | wc -l)
  result="ok"
  if [ "$rc" -ne 0 ] || [ "$artifacts" -gt 0 ]; then
    found=1
    result="FOUND $artifacts input(s), exit $rc (log: $log)"
    grep -E 'ERROR|panicked|deadly|timeout|out-of-memory|memory allocation' "$log" | head -3 | sed 's/^/    /'
    if [ "$keep" -eq 1 ]; then
      mkdir -p "tests/fuzz-regressions/$t"
      cp fuzz/artifacts/"$t"/* "tests/fuzz-regressions/$t/" 2>/dev/null
      result="$result; kept in tests/fuzz-regressions/$t/"
    fi
  fi
  printf '%-12s %12s %8s %8s %8s  %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
done
exit $found
