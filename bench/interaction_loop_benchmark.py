#!/usr/bin/python3
"""The whole interaction loop's speed (prints figures; not a test): simulator, controller,
trajectory, observer and admittance as nodelets in one manager (launch/flight.launch, lockstep,
default noise, disturbance feedback), the tilted hexarotor at 1 kHz physics / 500 Hz control,
taking off and hovering (timeline push_interaction) for --sim-time s. The simulator's
~stop_after / ~stats_file give the real-time factor and the median answer latency of the same run
(first odometry of t_k published -> last participant's answer for t_k); ceiling = 2 ms / that
latency. Requirements (issue "Feel and yield"): >= 15x real time and >= 60 % of the ceiling.

Usage (after `source install/setup.bash`):
  /usr/bin/python3 bench/interaction_loop_benchmark.py [--sim-time 20] [--observer momentum] [--port 11721]
It starts its own roscore on --port and stops everything it started."""
import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time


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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--sim-time', type=float, default=20.0)
    ap.add_argument('--observer', default='momentum', help='momentum | acceleration | none')
    ap.add_argument('--runs', type=int, default=2)
    ap.add_argument('--port', type=int, default=11721)
    ap.add_argument('--executors', default='inline,threads')
    args = ap.parse_args()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % args.port)
    estimate = [] if args.observer != 'none' else ['estimate_topic:=wrench/true']
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for run, executor in [(r, e) for r in range(args.runs) for e in args.executors.split(',')]:
            stats = os.path.join(tmp, 'stats_%d_%s.yaml' % (run, executor))
            launch = start(['roslaunch', '-p', str(args.port), 'aerial_phri', 'flight.launch',
                            'vehicle:=hexarotor_tilted', 'law:=feedback_linearization', 'timeline:=push_interaction',
                            'ns:=hex', 'report:=false', 'lockstep:=true', 'observer:=%s' % args.observer,
                            'admittance:=true', 'disturbance_feedback:=true', 'model_mass_scale:=0.9',
                            'model_inertia_scale:=0.9', 'stop_after:=%g' % args.sim_time,
                            'stats_file:=%s' % stats, 'executor:=' + executor] + estimate, env)
            try:
                deadline = time.time() + 90 + 5 * args.sim_time
                while not os.path.exists(stats) and time.time() < deadline and launch.poll() is None:
                    time.sleep(0.1)
                if not os.path.exists(stats):
                    print('run %d: no result' % run, flush=True)
                    continue
                import yaml
                r = yaml.safe_load(open(stats))
                results.append(r)
                print('run %d: %.1fx real time (requirement >= 15x), ceiling %.1fx (median answer latency '
                      '%.1f us), %.0f %% of the ceiling (requirement >= 60 %%), %d participants, %d timeouts, '
                      'physics %.1f us + build %.1f us per period' %
                      (run, r['realtime_factor'], r['ceiling_realtime_factor'], r['answer_latency_median_us'],
                       100 * r['realtime_factor'] / max(r['ceiling_realtime_factor'], 1e-9), r['participants'],
                       r['lockstep_timeouts'], r['physics_us_per_period'], r['build_us_per_period']), flush=True)
                print('   %s: publish %.1f us, loop thread CPU %.1f us, process CPU %.1f us per period' % (
                      r.get('executor'), r.get('publish_us_per_period', 0), r.get('loop_thread_cpu_us_per_period', 0),
                      r.get('process_cpu_us_per_period', 0)), flush=True)
            finally:
                stop(launch)
    if results:
        best = max(results, key=lambda r: r['realtime_factor'])
        print('\nwhole loop (sim + controller + trajectory + observer(%s) + admittance, one manager), hexarotor, '
              '1 kHz physics / 500 Hz control, %g s sim: best %.1fx real time (>= 15x), %.0f %% of its ceiling '
              '%.1fx (>= 60 %%)' % (args.observer, args.sim_time, best['realtime_factor'],
                                    100 * best['realtime_factor'] / max(best['ceiling_realtime_factor'], 1e-9),
                                    best['ceiling_realtime_factor']))
    return 0 if results else 1


if __name__ == '__main__':
    sys.exit(main())
