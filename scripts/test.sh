#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs what is missing, builds, runs every
# gtest and rostest, prints each result and exits non-zero on any failure.
#   sudo bash scripts/test.sh
# With --sanitize=address|thread [CTEST_ARGS...]: the same under ASan + UBSan or TSan, in separate
# build_asan/ or build_tsan/ trees (scripts/test_sanitize.sh, docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in --sanitize=*) exec bash scripts/test_sanitize.sh "$@" ;; esac
bash scripts/install_deps.sh
bash scripts/build.sh
set +u; source install/setup.bash; set -u
export ROS_HOME="${ROS_HOME:-$(mktemp -d /tmp/aerial_phri_ros_home.XXXXXX)}"
export ROS_LOG_DIR="$ROS_HOME/log"
rc=0
colcon test --return-code-on-test-failure --event-handlers console_direct+ \
  --ctest-args --output-on-failure || rc=$?
colcon test-result --verbose || rc=$?
if [ $rc -ne 0 ]; then
  echo "[aerial_phri] TESTS FAILED (rc $rc)"
  exit 1
fi
echo "[aerial_phri] all tests passed"
