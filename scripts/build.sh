#!/usr/bin/env bash
# Builds the package with colcon from the repository root (install deps first: install_deps.sh).
# Extra arguments go to colcon build. BUILD_SUFFIX=x uses build_x/ install_x/ log_x/ so that
# several builds of one checkout can run side by side. AERIAL_PHRI_BRIDGE=OFF builds without the
# MAVLink bridge (which needs PyPI at configure time for its pinned pymavlink), AERIAL_PHRI_CRAZYFLIE=OFF
# without the Crazyflie bridge (its pinned cflib venv). AERIAL_PHRI_SANITIZE=address|thread builds with
# the sanitizers (docs/testing.md; use it with a BUILD_SUFFIX, as scripts/test.sh --sanitize does).
set -euo pipefail
cd "$(dirname "$0")/.."
sfx=${BUILD_SUFFIX:+_${BUILD_SUFFIX}}
# Debian's colcon has only the sequential executor (one package at a time anyway): accept and
# drop --parallel-workers N so the usual invocation works.
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --parallel-workers) shift 2 ;;
    --parallel-workers=*) shift ;;
    *) args+=("$1"); shift ;;
  esac
done
set -- "${args[@]+"${args[@]}"}"
set +u; source /opt/ros/noetic/setup.bash 2>/dev/null || true; set -u
colcon --log-base "log${sfx}" build --build-base "build${sfx}" --install-base "install${sfx}" "$@" \
  --cmake-args -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_BUILD_TYPE=Release ${AERIAL_PHRI_BRIDGE:+-DAERIAL_PHRI_BRIDGE=$AERIAL_PHRI_BRIDGE} \
  ${AERIAL_PHRI_CRAZYFLIE:+-DAERIAL_PHRI_CRAZYFLIE=$AERIAL_PHRI_CRAZYFLIE} \
  ${AERIAL_PHRI_SANITIZE:+-DAERIAL_PHRI_SANITIZE=$AERIAL_PHRI_SANITIZE}
