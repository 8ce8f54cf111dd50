#!/usr/bin/python3
"""The whole interaction loop's speed, inline vs threads executor (prints figures; not a test):
simulator, controller, trajectory, observer and admittance as nodelets in one manager
(launch/flight.launch, lockstep, default noise, disturbance feedback), the tilted hexarotor at
1 kHz physics / 500 Hz control, taking off and hovering (timeline push_interaction) for
--sim-time s, once per executor per run, in the same invocation. The simulator's ~stop_after /
~stats_file give, per run: the real-time factor, the median answer latency (first odometry of
t_k published -> last participant's answer for t_k; ceiling = 2 ms / that latency), the physics,
state-building and publishing cost per period, and the CPU time per period of the simulator's
thread (inline: it runs the participants too) and of the whole process (wall-clock figures
depend on the machine's load, CPU figures much less). Beside them, the core cost of one control
period (law, allocation, observer, admittance) from the core benchmarks when they are built.
Requirements: issue "Feel and yield": >= 15x real time and >= 60 % of the ceiling; issue 11
(inline executor): inline >= 50x real time and >= 3x the threads mode.

Usage (after `source install/setup.bash`):
  /usr/bin/python3 bench/interaction_loop_benchmark.py [--sim-time 20] [--runs 2] [--executors inline,threads]
        [--observer momentum] [--port 11721] [--core-bench-dir build/aerial_phri/devel/lib/aerial_phri]
It starts its own roscore on --port and stops everything it started."""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))


def start(cmd, env):
    return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            preexec_fn=os.setsid)


def stop(p):
    if p and p.poll() is None:
        os.killpg(os.getpgid(p.pid), signal.SIGINT)
        try:
            p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(os.getpgid(p.pid), signal.SIGKILL)
            p.wait()


def core_costs(bench_dir):
    """Core cost of one control period's computations (us), from the Google benchmarks."""
    out = {}
    jobs = [('control_benchmark', 'BM_FeedbackLinearization$|BM_AllocateHexarotor/0', None),
            ('estimation_benchmark', 'BM_MomentumHexarotor', None)]
    for exe, filt, _ in jobs:
        path = os.path.join(bench_dir, exe)
        if not os.access(path, os.X_OK):
            continue
        try:
            res = subprocess.run([path, '--benchmark_filter=' + filt, '--benchmark_format=json',
                                  '--benchmark_min_time=0.2'], capture_output=True, text=True, timeout=60)
            for b in json.loads(res.stdout)['benchmarks']:
                scale = {'ns': 1e-3, 'us': 1.0, 'ms': 1e3}[b.get('time_unit', 'ns')]
                out[b['name']] = b['cpu_time'] * scale
        except (subprocess.SubprocessError, ValueError, KeyError):
            pass
    path = os.path.join(bench_dir, 'admittance_benchmark')
    if os.access(path, os.X_OK):
        try:
            line = subprocess.run([path], capture_output=True, text=True, timeout=60).stdout
            out['admittance'] = float(line.split('median')[1].split('us')[0])
        except (subprocess.SubprocessError, ValueError, IndexError):
            pass
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--sim-time', type=float, default=20.0)
    ap.add_argument('--observer', default='momentum', help='momentum | acceleration | none')
    ap.add_argument('--runs', type=int, default=2)
    ap.add_argument('--port', type=int, default=11721)
    ap.add_argument('--executors', default='inline,threads')
    ap.add_argument('--core-bench-dir', default=os.path.join(HERE, '..', 'build', 'aerial_phri', 'devel', 'lib', 'aerial_phri'))
    args = ap.parse_args()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % args.port)
    estimate = [] if args.observer != 'none' else ['estimate_topic:=wrench/true']
    executors = args.executors.split(',')
    results = {e: [] for e in executors}
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(args.runs):
            for executor in executors:  # interleaved, so both see the same machine load
                stats = os.path.join(tmp, 'stats_%d_%s.yaml' % (run, executor))
                launch = start(['roslaunch', '-p', str(args.port), 'aerial_phri', 'flight.launch',
                                'vehicle:=hexarotor_tilted', 'law:=feedback_linearization',
                                'timeline:=push_interaction', 'ns:=hex', 'report:=false', 'lockstep:=true',
                                'observer:=%s' % args.observer, 'admittance:=true', 'disturbance_feedback:=true',
                                'model_mass_scale:=0.9', 'model_inertia_scale:=0.9',
                                'stop_after:=%g' % args.sim_time, 'stats_file:=%s' % stats,
                                'executor:=' + executor] + estimate, env)
                try:
                    deadline = time.time() + 90 + 5 * args.sim_time
                    while not os.path.exists(stats) and time.time() < deadline and launch.poll() is None:
                        time.sleep(0.1)
                    if not os.path.exists(stats):
                        print('run %d %s: no result' % (run, executor), flush=True)
                        continue
                    with open(stats) as f:
                        r = yaml.safe_load(f)
                    results[executor].append(r)
                    print('run %d %-7s: %5.1fx real time, median answer latency %6.1f us (ceiling %5.1fx), '
                          'physics %.1f + build %.1f + publish %.1f us, CPU per period: loop thread %.1f us, '
                          'process %.1f us; clock wait %.1f us; %d participants (%d inline), %d timeouts, %d stalls' %
                          (run, r.get('executor', executor), r['realtime_factor'], r['answer_latency_median_us'],
                           r['ceiling_realtime_factor'], r['physics_us_per_period'], r['build_us_per_period'],
                           r.get('publish_us_per_period', 0), r.get('loop_thread_cpu_us_per_period', 0),
                           r.get('process_cpu_us_per_period', 0), r.get('inline_clock_wait_us_per_period', 0),
                           r['participants'],
                           r.get('inline_participants', 0), r['lockstep_timeouts'], r.get('inline_stalls', 0)),
                          flush=True)
                finally:
                    stop(launch)
    core = core_costs(os.path.abspath(args.core_bench_dir))
    if core:
        print('\ncore cost per control period (Google benchmark, CPU): %s' %
              ', '.join('%s %.2f us' % (k, v) for k, v in sorted(core.items())))
    print('\nwhole loop (sim + controller + trajectory + observer(%s) + admittance, one manager), hexarotor, '
          '1 kHz physics / 500 Hz control, %g s sim, %d run(s) each:' % (args.observer, args.sim_time, args.runs))
    med = {}
    for e in executors:
        rs = results[e]
        if not rs:
            print('  %s: no result' % e)
            continue
        med[e] = statistics.median(r['realtime_factor'] for r in rs)
        cpu = statistics.median(r.get('loop_thread_cpu_us_per_period', 0) for r in rs)
        print('  %-7s median %5.1fx real time (best %5.1fx); loop thread CPU %.1f us per 2 ms period -> %.0fx if it '
              'had a core to itself; physics %.1f us per period' %
              (e, med[e], max(r['realtime_factor'] for r in rs), cpu, 2000.0 / cpu if cpu > 0 else 0,
               statistics.median(r['physics_us_per_period'] for r in rs)))
    if 'inline' in med:
        print('  requirement: inline >= 50x real time: %s (%.1fx)' % ('met' if med['inline'] >= 50 else 'NOT met',
                                                                      med['inline']))
    if 'inline' in med and 'threads' in med and med['threads'] > 0:
        ratio = med['inline'] / med['threads']
        print('  requirement: inline >= 3x threads: %s (%.1fx)' % ('met' if ratio >= 3 else 'NOT met', ratio))
    return 0 if any(results.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
