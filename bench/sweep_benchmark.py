#!/usr/bin/python3
"""Sweeps on Dask vs aerial_phri_batch on the same trials (printed, not asserted; docs/sweeps.md).

  nice /usr/bin/python3 bench/sweep_benchmark.py [--trials 200] [--batch PATH] [--repeat 2]

Runs the same N trials (aerial_phri_batch sweep's defaults: hovering, a push of 0.5-3 N in a random
direction, 10 s of sim; seed 1) as
  1. aerial_phri_batch sweep --threads 1 and --threads 2 (the reference cost);
  2. aerial_phri.sweep on a LocalCluster of 1 and of 2 worker processes (1 thread each), the
     cluster started before the clock starts (its start-up is printed apart), tasks of 25 trials;
  3. the same with a setting sampled per trial from a continuous range (each trial loads its own
     scenario): the cost of a scenario load per trial;
and prints trials/s, the overhead per trial vs the batch runner on one thread (target <= 10 %),
the speed-up with 2 workers (target >= 1.8x on 2 cores), and the load average (the machine may be
shared: wall-clock figures depend on it). Each figure is the best of --repeat runs. The rows are
checked against the batch runner's CSV (to its printed precision).
"""
import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import pandas as pd

from aerial_phri import sweep


def find_batch(explicit):
    here = os.path.dirname(os.path.abspath(__file__))
    for b in [explicit, os.environ.get("AERIAL_PHRI_BATCH_BIN"),
              os.path.join(here, "..", "build", "aerial_phri", "devel", "lib", "aerial_phri", "aerial_phri_batch"),
              os.path.join(here, "..", "install", "lib", "aerial_phri", "aerial_phri_batch"),
              shutil.which("aerial_phri_batch")]:
        if b and os.access(b, os.X_OK):
            return os.path.abspath(b)
    sys.exit("aerial_phri_batch not found (build first, or --batch PATH)")


def load():
    return "%.1f %.1f %.1f" % os.getloadavg()


def timed_batch(binary, trials, threads, out):
    """(wall s, CPU s of the batch process)."""
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([binary, "sweep", "--runs", str(trials), "--threads", str(threads), "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)


def _cpu(client):
    # every worker process's CPU time plus this process's (the client, and LocalCluster's scheduler)
    return sum(client.run(time.process_time).values()) + time.process_time()


def timed_sweep(study, client, tmp):
    """(wall s, CPU s of workers + client + scheduler, rows)."""
    d = tempfile.mkdtemp(dir=tmp)
    c0 = _cpu(client)
    t0 = time.perf_counter()
    df = sweep.run(study, d, client=client, progress=False, plot=False, check=False)
    wall = time.perf_counter() - t0
    return wall, _cpu(client) - c0, df


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--task-size", type=int, default=25)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--batch", default=None)
    a = ap.parse_args()
    binary = find_batch(a.batch)
    tmp = tempfile.mkdtemp(prefix="aerial_phri_sweep_bench_")
    n = a.trials
    print("sweep benchmark: %d trials of 10 s sim, tasks of %d; %d cores; load average at start %s" %
          (n, a.task_size, os.cpu_count(), load()))
    res = {}
    csv = os.path.join(tmp, "batch.csv")
    for threads in (1, 2):
        runs = [timed_batch(binary, n, threads, csv) for _ in range(a.repeat)]
        res["batch%d" % threads] = min(w for w, _ in runs)
        res["batch%d_cpu" % threads] = min(c for _, c in runs)
        print("  aerial_phri_batch sweep --threads %d: %.2f s (%.1f trials/s), %.2f s CPU  [load %s]" %
              (threads, res["batch%d" % threads], n / res["batch%d" % threads], res["batch%d_cpu" % threads],
               load()))
    batch = pd.read_csv(csv)

    plain = sweep.Study(trials=n, seed=1, task_size=a.task_size)
    sampled = sweep.Study(trials=n, seed=1, task_size=a.task_size,
                          sample={"observer/momentum/gain": sweep.Uniform(0.8, 1.0, template=["x", "x", "x", 5, 5, 5])})
    for workers in (1, 2):
        t0 = time.perf_counter()
        client = sweep.connect(workers=workers)  # LocalCluster, processes, 1 thread each (as sweep.run's default)
        client.run(lambda: __import__("aerial_phri.sweep") and None)  # import on the workers before the clock
        start = time.perf_counter() - t0
        try:
            runs = [timed_sweep(plain, client, tmp) for _ in range(a.repeat)]
            best = min(w for w, _, _ in runs)
            df = runs[0][2]
            res["dask%d" % workers] = best
            res["dask%d_cpu" % workers] = min(c for _, c, _ in runs)
            sr = [timed_sweep(sampled, client, tmp) for _ in range(a.repeat)]
            ts = min(w for w, _, _ in sr)
            res["dask%d_sampled" % workers] = ts
            res["dask%d_sampled_cpu" % workers] = min(c for _, c, _ in sr)
        finally:
            sweep._close(client)
        print("  aerial_phri.sweep, LocalCluster of %d worker(s): %.2f s (%.1f trials/s), %.2f s CPU; a setting "
              "sampled per trial (a scenario load each): %.2f s, %.2f s CPU; cluster start-up %.1f s  [load %s]" %
              (workers, best, n / best, res["dask%d_cpu" % workers], ts, res["dask%d_sampled_cpu" % workers], start,
               load()))
        # same trials: the batch CSV prints 4-6 decimals (force_N 4)
        for col in ("force_N", "peak_deviation_m", "displacement_m", "estimate_error_N"):
            if not np.allclose(df[col], batch[col], rtol=0, atol=1e-4, equal_nan=True):
                print("  WARNING: column %s differs from aerial_phri_batch's" % col)

    per_batch = res["batch1"] / n
    over = (res["dask1"] - res["batch1"]) / n
    print("overhead per trial vs aerial_phri_batch on one thread: %.2f ms of %.1f ms (%+.1f %%; target <= 10 %%)" %
          (1e3 * over, 1e3 * per_batch, 100 * over / per_batch))
    print("2 workers vs 1: %.2fx (target >= 1.8x on 2 cores); aerial_phri_batch 2 threads vs 1: %.2fx" %
          (res["dask1"] / res["dask2"], res["batch1"] / res["batch2"]))
    cpu_over = (res["dask1_cpu"] - res["batch1_cpu"]) / n
    print("CPU time per trial (load-independent): aerial_phri_batch %.2f ms, aerial_phri.sweep on 1 worker %.2f ms "
          "(workers + client + scheduler): %+.1f %%" % (1e3 * res["batch1_cpu"] / n, 1e3 * res["dask1_cpu"] / n,
                                                       100 * cpu_over / (res["batch1_cpu"] / n)))
    print("a scenario load per trial (continuous sampled setting): %+.2f ms wall, %+.2f ms CPU per trial on 1 worker" %
          (1e3 * (res["dask1_sampled"] - res["dask1"]) / n, 1e3 * (res["dask1_sampled_cpu"] - res["dask1_cpu"]) / n))
    print("load average at the end %s" % load())
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
