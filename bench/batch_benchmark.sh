#!/usr/bin/env bash
# Batch runner benchmark (issue 11; printed, not asserted):
#  1. real-time factor per core: the main job's scenario (push_interaction, hexarotor, observer,
#     admittance, 42 s) five times on one thread; requirement >= 150x per core;
#  2. a sweep of 1000 push trials of 10 s each on 2 threads; requirement < 1 min.
# Usage: bash bench/batch_benchmark.sh [aerial_phri_batch binary] [runs (1000)] [threads (2)]
# Wall-clock figures depend on what else runs on the machine; the CPU-time figure beside them does not.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-}
if [ -z "$bin" ]; then
  for b in build/aerial_phri/devel/lib/aerial_phri/aerial_phri_batch install/lib/aerial_phri/aerial_phri_batch; do
    [ -x "$b" ] && bin=$b && break
  done
fi
[ -x "$bin" ] || { echo "aerial_phri_batch not found (build first, or pass its path)"; exit 1; }
runs=${2:-1000}
threads=${3:-2}
echo "== one core: the main job's scenario (42 s sim), 5 runs (requirement >= 150x real time per core)"
for i in 1 2 3 4 5; do "$bin" run --duration 42; done
echo "== sweep: $runs push trials of 10 s on $threads threads (requirement: 1000 trials on 2 cores < 60 s)"
out=$(mktemp --suffix=.csv)
/usr/bin/time -f "   wall %e s, CPU %U s user + %S s system" "$bin" sweep --runs "$runs" --threads "$threads" --out "$out" 2>&1 |
  grep -v '^\[' | sed 's/\r.*\r//'
rm -f "$out"
