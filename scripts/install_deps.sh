#!/usr/bin/env bash
# Installs every Debian 12 package aerial_phri needs to build, test and run its
# headless scenarios. Idempotent: packages already present are skipped by apt.
# Run as root (or with sudo available).
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

PKGS=(
  build-essential cmake git pkg-config
  catkin python3-catkin-pkg ros-core-dev ros-core rosbash ros-message-generation
  python3-genmsg python3-gencpp python3-genpy
  libtf2-ros-dev libtf2-eigen-dev libtf2-geometry-msgs-dev
  liburdf-dev liburdfdom-dev libtinyxml-dev libode-dev libeigen3-dev
  libgtest-dev librostest-dev python3-rostest
  libgeometry-msgs-dev libnav-msgs-dev libsensor-msgs-dev libstd-srvs-dev
  libtrajectory-msgs-dev libros-rosgraph-msgs-dev
  python3-geometry-msgs python3-nav-msgs python3-sensor-msgs python3-std-msgs
  python3-std-srvs python3-trajectory-msgs python3-rosgraph-msgs python3-visualization-msgs
  python3-rosbag python3-rospy python3-yaml python3-numpy python3-matplotlib
  ros-robot-state-publisher topic-tools librosbag-dev libtopic-tools-dev
  libnodelet-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure  # live tuning (docs/live_tuning.md)
  libbenchmark-dev libtinyxml2-dev liburdfdom-headers-dev libyaml-cpp-dev
  colcon python3-colcon-ros python3-colcon-cmake python3-colcon-bash
  python3-colcon-test-result
  rviz xvfb xauth libgl1-mesa-dri imagemagick  # rviz:=true, and rviz under Xvfb (scripts/screenshot_rviz.sh, rviz config test)
  python3-interactive-markers  # push_teleop's rviz marker (scripts/push_teleop)
  pybind11-dev python3-dev python3-pytest  # the Python API (cmake/python.cmake, docs/python.md) and its pytest tests
  python3-dask python3-distributed python3-pandas python3-optuna python3-tqdm  # sweeps and tuning on Dask (docs/sweeps.md)
  python3-venv  # the bridges' pinned venvs: pymavlink (scripts/mavlink_venv.sh), cflib (scripts/crazyflie_venv.sh)
)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "[aerial_phri] all ${#PKGS[@]} Debian packages already installed"
  exit 0
fi
echo "[aerial_phri] installing ${#missing[@]} Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "[aerial_phri] packages installed"
