"""aerial_phri.sweep on real Dask processes on loopback (issue: sweeps on Dask, "What it must show").

A `dask scheduler` and two `dask worker` processes (no nanny: a killed worker stays dead, its tasks
must run on the other one) are started per test on free ports (--port 0, the address read from
the scheduler file) and killed at the end, whatever happens. The 200-trial study (hovering start,
8 s of sim each) runs once in this process without Dask (workers=0, the reference), then on the
cluster: its trials.csv must be byte-identical (every column at full precision), every trial
exactly once; and again with one worker SIGKILLed after the third task has landed while it holds
tasks. No wall-clock bound: sim time and lockstep make the rows independent of the load."""
import json
import os
import signal
import subprocess
import tempfile
import time

import pandas as pd
import pytest

import aerial_phri
from aerial_phri import sweep

PY = "/usr/bin/python3"

# Short trials: hover, tare called at 2.5 s (done after its 1 s window), a push of 1-1.5 s from
# 3.6-4 s, 8 s of sim.
STUDY = dict(trials=200, seed=11, task_size=10, options={"duration": 8.0},
             ranges={"force": (0.5, 3.0), "push_start": (3.6, 4.0), "push_duration": (1.0, 1.5)},
             sample={"admittance/damping_ratio": sweep.Choice([[0.8, 0.8, 0.8, 1, 1, 1], [1.2, 1.2, 1.2, 1, 1, 1]])})


def _env():
    env = dict(os.environ)
    # the workers import aerial_phri (and aerial_phri.sweep) from where this process found it
    pkg_parent = os.path.dirname(os.path.dirname(os.path.abspath(aerial_phri.__file__)))
    env["PYTHONPATH"] = os.pathsep.join([pkg_parent] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


class Cluster:
    """A scheduler and n workers (separate processes, 127.0.0.1); stop() kills all of them."""

    def __init__(self, tmp, n_workers=2):
        self.procs = []
        self.workers = []
        self.logs = []
        self.file = os.path.join(tmp, "scheduler.json")
        env = _env()
        self._start([PY, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
                     "--no-dashboard", "--scheduler-file", self.file], env, tmp, "scheduler")
        deadline = time.monotonic() + 120
        while not os.path.exists(self.file):
            self._alive()
            if time.monotonic() > deadline:
                raise RuntimeError("dask scheduler wrote no %s in 120 s" % self.file)
            time.sleep(0.1)
        time.sleep(0.2)
        with open(self.file) as f:
            self.address = json.load(f)["address"]
        for k in range(n_workers):
            p = self._start([PY, "-m", "distributed.cli.dask_worker", self.address, "--nthreads", "1", "--no-nanny",
                             "--name", "w%d" % k, "--no-dashboard", "--death-timeout", "60"], env, tmp, "worker%d" % k)
            self.workers.append(p)

    def _start(self, cmd, env, tmp, name):
        log = open(os.path.join(tmp, name + ".log"), "w")
        self.logs.append(log)
        p = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(p)
        return p

    def _alive(self):
        for p in self.procs:
            if p.poll() is not None:
                raise RuntimeError("%s exited with %s" % (p.args[2], p.returncode))

    def client(self, n_workers):
        from distributed import Client
        c = Client(self.address, timeout=60)
        c.wait_for_workers(n_workers, timeout=300)
        return c

    def stop(self):
        for p in self.procs:
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)  # its own session: the process and anything it started
                except ProcessLookupError:
                    pass
        for p in self.procs:
            p.wait()
        for log in self.logs:
            log.close()


@pytest.fixture
def cluster():
    tmp = tempfile.mkdtemp(prefix="aerial_phri_dask_")
    c = Cluster(tmp)
    try:
        yield c
    finally:
        c.stop()


@pytest.fixture(scope="module")
def reference():
    """The single-process run of the study: trials.csv text and rows."""
    out = tempfile.mkdtemp(prefix="aerial_phri_sweep_ref_")
    df = sweep.run(sweep.Study(**STUDY), out, workers=0, progress=False, plot=False)
    with open(os.path.join(out, "trials.csv")) as f:
        return f.read(), df


def _check_every_trial_once(df, n):
    assert df["run"].is_unique, "a trial appears twice"
    assert sorted(df["run"]) == list(range(n)), "trials missing"


def test_reference_is_the_batch_runner_trial(reference):
    text, df = reference
    _check_every_trial_once(df, 200)
    assert list(df.columns) == sweep.COLUMNS + ["admittance/damping_ratio"]
    # trial i is aerial_phri_batch's run with push and noise seed 11 + i
    assert list(df["seed"]) == [11 + i for i in range(200)]
    # the pushes did something: the compliant vehicle yielded to each
    assert (df["peak_deviation_m"] > 0).all()
    print("reference: %d trials, median peak %.1f mm, median displacement/(F/K) %.3f" %
          (len(df), 1e3 * df["peak_deviation_m"].median(), df["displacement_over_f_over_k"].median()))


def test_two_workers_give_the_single_process_rows(cluster, reference, tmp_path):
    client = cluster.client(2)
    try:
        seen = set()

        def on_task(done, total):
            seen.update(w for w, keys in client.processing().items() if keys)

        df = sweep.run(sweep.Study(**STUDY), str(tmp_path / "s"), client=client, progress=False, plot=True,
                       on_task=on_task)
    finally:
        client.close()
    _check_every_trial_once(df, 200)
    assert len(seen) == 2, "both workers ran tasks (saw %s)" % seen
    with open(tmp_path / "s" / "trials.csv") as f:
        assert f.read() == reference[0], "rows differ from the single-process run"
    pd.testing.assert_frame_equal(df, reference[1], check_exact=True)
    assert (tmp_path / "s" / "summary.png").stat().st_size > 10000


def test_worker_killed_mid_study_every_trial_exactly_once(cluster, reference, tmp_path):
    client = cluster.client(2)
    killed = {}
    try:
        addr_of = {}
        for addr, info in client.scheduler_info()["workers"].items():
            addr_of[info["name"]] = addr
        victim = cluster.workers[1]

        def on_task(done, total):
            if done == 3 and not killed:
                held = client.processing().get(addr_of["w1"], ())
                killed["held"] = len(held)
                os.kill(victim.pid, signal.SIGKILL)
                victim.wait()
                killed["at"] = done

        df = sweep.run(sweep.Study(**STUDY), str(tmp_path / "k"), client=client, progress=False, plot=False,
                       on_task=on_task)
        workers_left = len(client.scheduler_info()["workers"])
    finally:
        client.close()
    assert killed.get("at") == 3
    print("killed worker w1 after 3 of 20 tasks, holding %d tasks; %d worker(s) left" % (killed["held"],
                                                                                      workers_left))
    assert killed["held"] >= 1, "the killed worker held no task: the test did not exercise a re-run"
    assert workers_left == 1
    _check_every_trial_once(df, 200)
    with open(tmp_path / "k" / "trials.csv") as f:
        assert f.read() == reference[0], "rows differ from the single-process run after the kill"
    chunks = sorted(os.listdir(tmp_path / "k" / "chunks"))
    assert chunks == ["task_%06d.csv" % t for t in range(20)], "a chunk missing, or a stray file left: %s" % chunks
