#!/usr/bin/env bash
# make fuzz: runs each libFuzzer target of build-fuzz/ (tests/fuzz/) for a
# bounded time, one after the other, single process, at low priority (the
# machine may be shared). Usage: scripts/fuzz.sh BUILD_DIR SECONDS [TARGET...]
# (targets: config frame checkpoint outline; default all).
#
# Corpora: BUILD_DIR/corpus/<target>/ (kept between runs, grows) seeded from
# tests/fuzz/corpus/<target>/, the shipped configs (config) and a small run's
# frames and checkpoints (tests/fuzz/checkpoint_config.json, run here by the
# fuzz build's granfem). A finding is written to BUILD_DIR/artifacts/<target>/
# and ends the script with status 1; the figures of each target's run are in
# BUILD_DIR/fuzz_summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1 seconds=$2
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config frame checkpoint outline)
build=$(realpath "$build")
src=$PWD
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1}
export LSAN_OPTIONS=suppressions=$src/tests/sanitize/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export DISPLAY=

seed_run=$build/seed_run
if [ ! -d "$seed_run/checkpoints" ]; then
  echo "granfem fuzz: seed run (frames, checkpoints) in $seed_run"
  "$build/granfem" run tests/fuzz/checkpoint_config.json --out "$seed_run" --quiet >/dev/null
fi
seeds_of() {
  case $1 in
    config) echo "$src/tests/fuzz/corpus/config $src/configs $src/configs/paper $src/configs/validation" ;;
    frame) echo "$src/tests/fuzz/corpus/frame $seed_run/frames" ;;
    checkpoint) echo "$src/tests/fuzz/corpus/checkpoint $seed_run/checkpoints" ;;
    outline) echo "$src/tests/fuzz/corpus/outline" ;;
  esac
}

summary=$build/fuzz_summary.txt
: >"$summary"
status=0
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t artifacts=$build/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  log=$build/fuzz_$t.log
  echo "granfem fuzz: $t for $seconds s (log $log)"
  # -timeout: an input taking over 20 s is a hang (a seed takes well under
  # one); -malloc_limit_mb: one allocation of 2 GiB for a small input is a
  # finding; -rss_limit_mb: so is a process of 2 GiB, except for the outline
  # target, whose process grows by about 0.6 MB per input over thousands of
  # inputs (2 GiB after 2,951 of them: each input opens and closes a Gmsh
  # session, which keeps a few kB per session even uninstrumented, and the
  # ASan allocator keeps freed memory), while any one input alone peaks at
  # ~260 MB: 6 GiB lets a 10-minute run finish and still catches a runaway
  # input.
  rss=2048
  [ "$t" = outline ] && rss=6144
  # shellcheck disable=SC2046
  if ! nice -n 10 "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=$rss \
      -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" $(seeds_of "$t") \
      >"$log" 2>&1; then
    echo "granfem fuzz: $t found a fault: $(ls "$artifacts")" | tee -a "$summary"
    status=1
  fi
  last=$(grep -E "^#[0-9]+" "$log" | tail -1 || true)
  execs=$(grep -E "stat::number_of_executed_units" "$log" | awk '{print $2}' || true)
  echo "$t: ${seconds} s, executions ${execs:-?}, last status: $last, corpus files $(ls "$corpus" | wc -l)" \
    | tee -a "$summary"
done
exit $status
