#!/usr/bin/env bash
# Sweeps on Dask vs aerial_phri_batch on the same trials (bench/sweep_benchmark.py; printed, not
# asserted): trials/s with 1 and 2 LocalCluster workers, overhead per trial (target <= 10 %), speed-up
# with 2 workers (target >= 1.8x on 2 cores). Run from a built tree:
#   bash bench/sweep_benchmark.sh [--trials 200] [--repeat 2] [--batch PATH]
# Wall-clock figures depend on what else runs on the machine: it prints the load average.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -f build/aerial_phri/devel/setup.bash ]; then
  set +u; source build/aerial_phri/devel/setup.bash; set -u
elif [ -f install/setup.bash ]; then
  set +u; source install/setup.bash; set -u
fi
exec nice /usr/bin/python3 bench/sweep_benchmark.py "$@"
