#!/usr/bin/env bash
# The whole test suite (scripts/test.sh) with two busy loops per core beside it, run again and again
# until it passes N times in a row (docs/testing.md, "The suite under load"):
#   bash scripts/test_under_load.sh [N=3] [MAX_RUNS=2N]
# The loops run in this script's own session, so under Linux autogroup scheduling they and the
# suite's processes share the CPU thread against thread (as on a CI runner), not session against
# session. The tree is built once before the loops start: the build is not under test. Each run's
# log, the load average every 30 s and a one-line summary per run go to $AERIAL_PHRI_LOAD_DIR
# (default /tmp/aerial_phri_under_load.XXXXXX). Exits 0 once N runs in a row passed, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
need=${1:-3}
max_runs=${2:-}
case "$need,$max_runs" in *[!0-9,]*|,*) echo "[aerial_phri] usage: $0 [N] [MAX_RUNS] (whole numbers)" >&2; exit 2 ;; esac
max_runs=${max_runs:-$((2 * need))}
if [ "$need" -lt 1 ] || [ "$max_runs" -lt "$need" ]; then
  echo "[aerial_phri] need N >= 1 and MAX_RUNS >= N (got N $need, MAX_RUNS $max_runs)" >&2; exit 2
fi
out=${AERIAL_PHRI_LOAD_DIR:-$(mktemp -d /tmp/aerial_phri_under_load.XXXXXX)}
mkdir -p "$out"
echo "[aerial_phri] installing and building first (log: $out/prebuild.log)"
{ bash scripts/install_deps.sh && bash scripts/build.sh; } > "$out/prebuild.log" 2>&1 ||
  { echo "[aerial_phri] the build failed before any load was started: $out/prebuild.log" >&2; exit 1; }
n_loops=$((2 * $(nproc)))
pids=()
cleanup() { [ ${#pids[@]} -eq 0 ] || kill "${pids[@]}" 2>/dev/null || true; }
trap cleanup EXIT
for _ in $(seq "$n_loops"); do sh -c 'while :; do :; done' & pids+=($!); done
summary=$out/summary.txt
echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo '?'), $n_loops busy loops on $(nproc) cores from $(date -u +%T)" | tee "$summary"
streak=0
for run in $(seq "$max_runs"); do
  start=$(date +%s)
  ( while :; do cut -d' ' -f1 /proc/loadavg >> "$out/load_$run.txt"; sleep 30; done ) & sampler=$!
  rc=0
  bash scripts/test.sh > "$out/run_$run.log" 2>&1 || rc=$?
  kill "$sampler" 2>/dev/null || true
  load=$(sort -n "$out/load_$run.txt" | sed -n '1p;$p' | tr '\n' ' ')
  failed=$(grep -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+: .*(Failed|Timeout|Not Run|Exception)' "$out/run_$run.log" |
           sed -E 's/.*Test +#[0-9]+: ([^ ]+).*/\1/' | tr '\n' ' ' || true)
  echo "run $run: rc $rc, $(( $(date +%s) - start )) s, load (1 min) $load, $(grep -Eo '[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "$out/run_$run.log" | tail -1)${failed:+; failed: $failed}" | tee -a "$summary"
  if [ "$rc" -eq 0 ]; then streak=$((streak + 1)); else streak=0; fi
  if [ "$streak" -ge "$need" ]; then
    echo "[aerial_phri] $need runs in a row passed under load ($run run(s)); logs in $out" | tee -a "$summary"
    exit 0
  fi
  [ $((max_runs - run)) -ge $((need - streak)) ] || break
done
echo "[aerial_phri] UNDER LOAD: not $need passes in a row within $max_runs runs; logs in $out" | tee -a "$summary"
exit 1
