#!/usr/bin/env bash
# Runs one headless scenario launch (default: push_interaction) from a built, sourced workspace
# and leaves its report in output/ (OUTPUT_DIR=... for another directory).
# Usage: scripts/run_scenario.sh [launch name] [roslaunch args]
# A scenario that fails (a bad argument, a node that refuses to start, no report) prints
# roslaunch's own error and exits non-zero.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-push_interaction}
[ $# -gt 0 ] && shift
export ROS_HOME="${ROS_HOME:-$(mktemp -d /tmp/aerial_phri_ros_home.XXXXXX)}"
out="${OUTPUT_DIR:-$(pwd)/output}"
log="$out/${RUN_TAG:-$scenario}.log"   # RUN_TAG names the log when one scenario runs several times
mkdir -p "$out"
echo "[aerial_phri] scenario $scenario $* (simulated, headless) ..."
start=$(date +%s)
# A private master on a free port, so a roscore left running elsewhere is never used.
port=$(( 20000 + RANDOM % 20000 ))
export ROS_MASTER_URI="http://localhost:${port}"
rc=0
# The launch file by its path (rospack's first aerial_phri): `roslaunch PKG FILE` refuses a package
# found twice (a source tree and an install space on the path).
file="$(rospack find aerial_phri)/launch/${scenario}.launch"
timeout --signal=INT 900 roslaunch -p "$port" --screen "$file" output_dir:="$out" "$@" > "$log" 2>&1 || rc=$?
# The report's own lines: its "=== " headers and the indented lines after them (down to its
# "plot:" lines), skipping any log line of another node in between.
awk '/^=== /{on=1} on && (/^=== / || /^  /){print}' "$log"
echo "[aerial_phri] $scenario took $(( $(date +%s) - start )) s wall; full log: $log"
if ! grep -q '^=== ' "$log"; then
  # roslaunch's own words: its exception (a refused argument: "Invalid <arg> tag: ..."), else the
  # errors and fatal lines of the nodes, else the end of the log; colours stripped.
  plain=$(sed 's/\x1b\[[0-9;]*[A-Za-z]//g; s/\x1b\][^\x07]*\x07//g' "$log")
  why=$(printf '%s\n' "$plain" | awk '/RLException|^Invalid |^Resource not found|^ERROR|cannot launch/{on=1} on' | \
        grep -v '^Arg xml is\|^The traceback' | head -20 || true)
  [ -n "$why" ] || why=$(printf '%s\n' "$plain" | grep -E '\[(FATAL|ERROR)\]|REQUIRED process|has died' | head -20 || true)
  [ -n "$why" ] || why=$(printf '%s\n' "$plain" | tail -20 || true)
  echo "[aerial_phri] scenario $scenario failed (roslaunch exit code $rc), produced no report; roslaunch said:" >&2
  printf '%s\n' "$why" | sed 's/^/  | /' >&2
  exit 1
fi
