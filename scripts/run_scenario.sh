#!/usr/bin/env bash
# Runs one headless scenario launch (default: push_interaction) from a built, sourced workspace
# and leaves its report in output/. Usage: scripts/run_scenario.sh [launch name] [roslaunch args]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-push_interaction}
[ $# -gt 0 ] && shift
export ROS_HOME="${ROS_HOME:-$(mktemp -d /tmp/aerial_phri_ros_home.XXXXXX)}"
out="$(pwd)/output"
log="$out/${RUN_TAG:-$scenario}.log"   # RUN_TAG names the log when one scenario runs several times
mkdir -p "$out"
echo "[aerial_phri] scenario $scenario $* (simulated, headless) ..."
start=$(date +%s)
# A private master on a free port, so a roscore left running elsewhere is never used.
port=$(( 20000 + RANDOM % 20000 ))
export ROS_MASTER_URI="http://localhost:${port}"
timeout --signal=INT 900 roslaunch -p "$port" --screen aerial_phri "${scenario}.launch" \
  output_dir:="$out" "$@" > "$log" 2>&1 || true
# The report's own lines: its "=== " headers and the indented lines after them (down to its
# "plot:" lines), skipping any log line of another node in between.
awk '/^=== /{on=1} on && (/^=== / || /^  /){print}' "$log"
echo "[aerial_phri] $scenario took $(( $(date +%s) - start )) s wall; full log: $log"
grep -q '^=== ' "$log" || { echo "[aerial_phri] scenario produced no report"; exit 1; }
