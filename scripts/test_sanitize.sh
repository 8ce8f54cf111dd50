#!/usr/bin/env bash
# The test suite under the sanitizers (docs/testing.md), called by scripts/test.sh --sanitize=MODE:
#   bash scripts/test.sh --sanitize=address [CTEST_ARGS...]   # ASan + UBSan, every test but the real-time flights
#   bash scripts/test.sh --sanitize=thread  [CTEST_ARGS...]   # TSan, the threaded subset below
# Builds the whole tree (core, nodes, nodelets, tests) with AERIAL_PHRI_SANITIZE=MODE into
# build_asan/ install_asan/ log_asan/ (build_tsan/ ... for thread), so the normal build is untouched,
# then runs the tests with every sanitizer report written to a file, and fails if any test fails
# or any process wrote a report (a report from a process a test does not check still fails the
# run). --no-build reuses build_asan/ (or build_tsan/) as it is, e.g. after building some targets
# with cmake --build. Other arguments go to ctest, e.g. -R 'executor|lockstep' to run a subset.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1#--sanitize=}
shift
build=1
if [ "${1:-}" = --no-build ]; then build=0; shift; fi
case "$mode" in
  address) sfx=asan ;;
  thread) sfx=tsan ;;
  *) echo "[aerial_phri] --sanitize must be address or thread (got '$mode')" >&2; exit 2 ;;
esac
ctest_args=("$@")
# TSan: the tests whose threads share state with the lockstep transport: the inline executor and
# the direct hand-over (executor_identical, lockstep_topic, haptic_identical, state_source_nodelets,
# sim_participants, admittance_faults, which destroys direct subscribers mid-run), the lockstep
# unit tests, and the batch runner's worker threads (batch_*).
tsan_subset='executor_identical|lockstep_topic|lockstep_stamped_buffer|sim_lockstep_barrier|haptic_identical|state_source_nodelets|sim_participants|admittance_faults|batch_'
if [ "$mode" = thread ] && [ ${#ctest_args[@]} -eq 0 ]; then ctest_args=(-R "$tsan_subset"); fi
# ASan: every test but the three real-time flights (the simulator on the wall clock, nothing
# awaited). Instrumented, the controller cannot keep the control rate (the free-running one
# answered 131 of 500 states per second under ASan and the blind failsafe's open-loop descent then
# flipped the vehicle): a different flight, not a memory error. The watchdogs and the blind
# failsafe run under ASan in the controller participant's unit tests; the free-running path (state
# ages) only in these flights, i.e. not under ASan.
realtime_flights='watchdog_blind|reference_killed_realtime'
if [ "$mode" = address ] && [ ${#ctest_args[@]} -eq 0 ]; then ctest_args=(-E "$realtime_flights"); fi
# ASan: python_api without test_sweep_dask.py. Its three Dask studies run 200 push trials each
# (about 600 in all), and instrumented each trial took about 11 s: its single-process reference
# alone reached 9 of its 20 ten-trial chunks in 17 min, so the file would run for over an hour.
# The same core code runs under ASan in test_run_trials.py, test_sweep.py and the batch tests.
if [ "$mode" = address ]; then
  export PYTEST_ADDOPTS="${PYTEST_ADDOPTS:+$PYTEST_ADDOPTS }--ignore=$PWD/test/python/test_sweep_dask.py"
fi
supp_dir=$PWD/scripts/sanitize

build_dir=build_$sfx/aerial_phri
start=$(date +%s)
if [ $build -eq 1 ]; then
  bash scripts/install_deps.sh
  export MAKEFLAGS=${MAKEFLAGS:--j2}
  BUILD_SUFFIX=$sfx AERIAL_PHRI_SANITIZE=$mode nice bash scripts/build.sh
fi
built=$(date +%s)
if ! grep -q "^AERIAL_PHRI_SANITIZE:STRING=$mode\$" "$build_dir/CMakeCache.txt" 2>/dev/null; then
  echo "[aerial_phri] $build_dir is not an AERIAL_PHRI_SANITIZE=$mode build" >&2; exit 2
fi
# ctest in the build tree, as colcon test does; each test sets up the devel space itself.
set +u; source "$build_dir/devel/setup.bash"; set -u
export ROS_HOME="${ROS_HOME:-$(mktemp -d /tmp/aerial_phri_ros_home.XXXXXX)}"
export ROS_LOG_DIR="$ROS_HOME/log"
# The rostests' time-limit attributes (hang guards, in wall time) scale with this: an instrumented
# process runs several times slower (ASan about 2-4x, TSan 5-15x), so the normal limits would stop
# flights that are only slow. The lockstep tests' results are in sim time and do not change.
if [ "$mode" = address ]; then default_scale=4; else default_scale=8; fi
export AERIAL_PHRI_TEST_TIME_SCALE=${AERIAL_PHRI_TEST_TIME_SCALE:-$default_scale}
reports=$(mktemp -d /tmp/aerial_phri_${sfx}_reports.XXXXXX)
# Every instrumented process (our nodes and gtests; the nodelet manager through the preloading
# wrapper the build puts in lib/nodelet/) writes its reports to $reports/<kind>.<exe>.<pid>.
# UBSan aborts on the first report (the build uses -fno-sanitize-recover=undefined); beside ASan,
# GCC 12's UBSan ignores log_path and prints to stderr, so its reports are also looked for in the
# test output and in the nodes' logs (ROS_LOG_DIR) below.
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$reports/ubsan:log_exe_name=1"
export ASAN_OPTIONS="log_path=$reports/asan:log_exe_name=1:detect_leaks=1:suppressions=$supp_dir/asan.supp"
export LSAN_OPTIONS="suppressions=$supp_dir/lsan.supp:print_suppressions=0"
# exitcode=0: a TSan finding fails the run through its report file (counted below), not through
# the exit status of a process a test checks: TSan sets it to 66 after any report, and
# sim_participants, which asserts the simulator's exit status, then failed for the wrong reason.
# ignore_noninstrumented_modules=1: interceptors (free, delete, memcpy...) called from Debian's
# uninstrumented libraries record no accesses. roscpp drops its references to messages, callbacks
# and buffers in code TSan cannot see, so the free that follows looked like a race with every
# earlier read of ours (state_source_nodelets: 41 reports without it, 2 with it).
export TSAN_OPTIONS="log_path=$reports/tsan:log_exe_name=1:second_deadlock_stack=1:exitcode=0:ignore_noninstrumented_modules=1:suppressions=$supp_dir/tsan.supp"
rc=0
ctest_log=$ROS_HOME/ctest_output.log
(cd "$build_dir" && ctest --output-on-failure "${ctest_args[@]+"${ctest_args[@]}"}") 2>&1 |
  tee "$ctest_log" || rc=$?
done_s=$(date +%s)
n_reports=0
# Our nodelet libraries are loaded after the runtime's in-process symboliser has read the module
# list, so their frames come out as <null>: symbolise them offline (scripts/sanitize/
# symbolize_reports.py, next to each report as <report>.symbolised) and print that copy.
if compgen -G "$reports/*" > /dev/null; then
  command -v llvm-symbolizer > /dev/null ||
    echo "[aerial_phri] llvm-symbolizer not found: our libraries' frames stay <null> (apt-get install llvm)"
  /usr/bin/python3 scripts/sanitize/symbolize_reports.py --lib-dir "$build_dir/devel/lib" "$reports"/* || true
fi
for f in "$reports"/*; do
  [ -e "$f" ] || continue
  case "$f" in *.symbolised) continue ;; esac
  n_reports=$((n_reports + 1))
  echo "[aerial_phri] ===== sanitizer report $f"
  if [ -e "$f.symbolised" ]; then cat "$f.symbolised"; else cat "$f"; fi
done
ubsan_pattern='[^ ]+:[0-9]+:[0-9]+: runtime error: '
# ctest's LastTest.log holds the whole output of every test, passed ones included.
scan=("$build_dir/Testing/Temporary/LastTest.log" "$ROS_LOG_DIR")
if grep -rEq "$ubsan_pattern" "${scan[@]}" 2>/dev/null; then
  echo "[aerial_phri] ===== UBSan reports (stderr of the tests and the nodes' logs)"
  grep -rE -A12 "$ubsan_pattern" "${scan[@]}" 2>/dev/null || true
  n_reports=$((n_reports + $(grep -rEh "$ubsan_pattern" "${scan[@]}" 2>/dev/null | wc -l)))
fi
echo "[aerial_phri] sanitize=$mode: build $((built - start)) s, tests $((done_s - built)) s," \
     "$n_reports sanitizer report file(s) in $reports"
if [ $rc -ne 0 ] || [ $n_reports -ne 0 ]; then
  echo "[aerial_phri] SANITIZER TESTS FAILED (rc $rc, $n_reports report(s))"
  exit 1
fi
echo "[aerial_phri] all sanitizer tests passed, 0 reports"
