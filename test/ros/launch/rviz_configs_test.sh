#!/usr/bin/env bash
# Opens every saved rviz config (rviz/*.rviz) under Xvfb for a few seconds (software GL) and fails
# if a config is not valid YAML with displays, if rviz exits or crashes before it is stopped, or if
# it prints an error (e.g. a display class that does not exist: "PluginlibFactory: The plugin for
# class 'rviz/...' failed to load"). Its own roscore on a free port (rviz waits for a master).
# Usage: rviz_configs_test.sh SOURCE_DIR [seconds per config, default 8]
set -u
src=${1:?source dir}
secs=${2:-8}
fail=0
for t in rviz Xvfb /usr/bin/python3 roscore; do
  command -v "$t" >/dev/null || { echo "FAIL: $t not installed (scripts/install_deps.sh)"; exit 1; }
done
work=$(mktemp -d)
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port ROS_HOME=$work/ros LIBGL_ALWAYS_SOFTWARE=1
roscore -p "$port" >"$work/roscore.log" 2>&1 &
core=$!
# Xvfb picks a free display itself (-displayfd), so parallel runs do not collide.
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $core $xvfb 2>/dev/null; wait $core $xvfb 2>/dev/null; rm -rf "$work"' EXIT
for i in $(seq 50); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || { echo "FAIL: Xvfb did not start"; cat "$work/xvfb.log"; exit 1; }
export DISPLAY=:$(cat "$work/display")
for i in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done

configs=("$src"/rviz/*.rviz)
[ -e "${configs[0]}" ] || { echo "FAIL: no rviz/*.rviz under $src"; exit 1; }
for cfg in "${configs[@]}"; do
  name=$(basename "$cfg")
  # 1. The file itself: YAML with a display list, each display of a known rviz class.
  if ! /usr/bin/python3 - "$cfg" <<'PY'
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))
d = c["Visualization Manager"]["Displays"]
assert isinstance(d, list) and d, "no displays"
for x in d:
    assert str(x.get("Class", "")).startswith("rviz/"), "display %r has no rviz class" % x.get("Name")
assert c["Visualization Manager"]["Global Options"]["Fixed Frame"] == "world", "fixed frame is not world"
print("  %s: %d displays: %s" % (sys.argv[1].split("/")[-1], len(d), ", ".join(x["Name"] for x in d)))
PY
  then echo "FAIL: $name is not a valid rviz config"; fail=1; continue; fi
  # 2. rviz opens it and keeps running for $secs s without an error.
  timeout -s INT "$secs" rviz -d "$cfg" >"$work/$name.log" 2>&1
  rc=$?
  errors=$(grep -E '\[ERROR\]|\[FATAL\]|Segmentation|terminate called|core dumped|Aborted' "$work/$name.log")
  if [ "$rc" -ne 124 ] && [ "$rc" -ne 0 ]; then
    echo "FAIL: rviz -d $name exited with code $rc before it was stopped"; tail -20 "$work/$name.log"; fail=1
  elif [ "$rc" -eq 0 ]; then
    echo "FAIL: rviz -d $name exited by itself within $secs s"; tail -20 "$work/$name.log"; fail=1
  elif [ -n "$errors" ]; then
    echo "FAIL: rviz -d $name printed errors:"; grep -B5 -E '\[ERROR\]|\[FATAL\]|Segmentation|terminate called|core dumped|Aborted' "$work/$name.log"; fail=1
  else
    echo "ok: rviz -d $name ran $secs s under Xvfb without errors"
  fi
done
exit $fail
