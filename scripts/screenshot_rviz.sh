#!/usr/bin/env bash
# Runs a scenario with rviz under Xvfb (software GL) and saves a PNG of the screen when sim time
# reaches AT seconds; then stops everything it started.
#   bash scripts/screenshot_rviz.sh [--docs] [--force] [--dry-run] [OUT.png] [AT] [LAUNCH] [launch args...]
# OUT is relative to the directory you call it from (default: ./screenshot_hexarotor.png). Files
# in the repository's docs/ are never overwritten unless asked: --docs writes the default picture
# to docs/screenshot_hexarotor.png (or OUT, under docs/), --force overwrites any existing OUT.
# --dry-run prints where the picture would go and exits.
# Default scene: push_interaction.launch in lockstep, the simulator frozen at t = 17 s
# (stop_after:=17; the picture does not depend on machine load): the hexarotor 2 s into the 2 N
# shove, the true wrench red, the observer's estimate blue, the shaped reference displaced from the
# nominal one. Other launch files: pass their arguments after LAUNCH (e.g. realtime:=true);
# rviz:=true is added. Needs the build sourced (install/setup.bash) and Xvfb + imagemagick
# (scripts/install_deps.sh). Its own roscore on a free port.
set -euo pipefail
caller=$(pwd)
repo=$(cd "$(dirname "$0")/.." && pwd)
docs=0 force=0 dry=0
while [ $# -gt 0 ]; do
  case "$1" in
    --docs) docs=1; shift ;;
    --force) force=1; shift ;;
    --dry-run) dry=1; shift ;;
    --) shift; break ;;
    -*) echo "screenshot_rviz: unknown option $1 (valid: --docs --force --dry-run)" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -gt 0 ] && [ -n "$1" ]; then
  out=$1
  if [ "$docs" = 1 ] && [ "${out#/}" = "$out" ] && [ "${out#docs/}" = "$out" ]; then out="docs/$out"; fi
  base=$([ "$docs" = 1 ] && [ "${out#/}" = "$out" ] && echo "$repo" || echo "$caller")
else
  out=screenshot_hexarotor.png
  [ "$docs" = 1 ] && out=docs/screenshot_hexarotor.png
  base=$([ "$docs" = 1 ] && echo "$repo" || echo "$caller")
fi
case "$out" in /*) ;; *) out="$base/$out" ;; esac
out=$(realpath -m -- "$out")
case "$out" in
  "$repo"/docs/*)
    if [ -e "$out" ] && [ "$docs" = 0 ] && [ "$force" = 0 ]; then
      echo "screenshot_rviz: $out exists in the repository's docs/: not overwritten (--docs or --force to replace it)" >&2
      exit 2
    fi ;;
esac
if [ "$dry" = 1 ]; then echo "screenshot_rviz: would write $out"; exit 0; fi
cd "$repo"
at=${2:-17}
launch=${3:-push_interaction.launch}
shift $(( $# < 3 ? $# : 3 ))
[ $# -eq 0 ] && [ "$launch" = push_interaction.launch ] && set -- stop_after:="$at"
for t in Xvfb import roslaunch roscore; do
  command -v "$t" >/dev/null || { echo "screenshot_rviz: $t not found (scripts/install_deps.sh; source install/setup.bash)" >&2; exit 1; }
done
work=$(mktemp -d)
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port ROS_HOME=$work/ros LIBGL_ALWAYS_SOFTWARE=1
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT -- "-$p" 2>/dev/null || true; done
  sleep 5
  for p in "${pids[@]}"; do kill -KILL -- "-$p" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
# Each in its own process group (setsid) so that cleanup stops it with all its children.
setsid Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" >"$work/xvfb.log" 2>&1 &
pids+=($!)
for i in $(seq 50); do [ -s "$work/display" ] && break; sleep 0.1; done
export DISPLAY=:$(cat "$work/display")
setsid roslaunch "$(rospack find aerial_phri)/launch/$launch" rviz:=true output_dir:="$work/output" "$@" >"$work/launch.log" 2>&1 &
pids+=($!)
echo "screenshot_rviz: $launch rviz:=true $* on DISPLAY $DISPLAY; waiting for sim time $at s"
for i in $(seq 300); do rosparam get /use_sim_time >/dev/null 2>&1 && break; sleep 0.2; done
# One ROS client waits for /clock (sim time) to reach AT s, or gives up after a wall timeout.
if ! t=$(/usr/bin/python3 - "$at" <<'PY'
import sys, time, rospy
from rosgraph_msgs.msg import Clock
at = float(sys.argv[1]); got = []
rospy.init_node("screenshot_clock", anonymous=True, disable_signals=True)
rospy.Subscriber("/clock", Clock, lambda m: got.append(m.clock.to_sec()))
deadline = time.time() + 4 * at + 120
while time.time() < deadline and not (got and got[-1] >= at - 0.05):
    time.sleep(0.05)
print("%.2f" % got[-1] if got else "none")
sys.exit(0 if got and got[-1] >= at - 0.05 else 1)
PY
); then
  echo "screenshot_rviz: sim time did not reach $at s (last: $t); launch log:" >&2
  tail -30 "$work/launch.log" >&2; exit 1
fi
mkdir -p "$(dirname "$out")"
sleep 3  # rviz draws what arrived (software GL: a few frames per second)
import -window root "$out"
echo "screenshot_rviz: wrote $out at sim time ${t} s"
