#!/usr/bin/python3
"""Parameters of an earlier run on the same master do not leak into the next (clear_params="true"
on every node and nodelet loader of the shipped launch files). On one roscore:
  1. push_interaction.launch duration:=3  (loads the person's pushes into /report/pushes and the
     super_twisting gains into the controller nodelet's private /hex/controller/super_twisting)
  2. hover_and_reorient.launch duration:=16  (no pushes; feedback_linearization)
and then: /report/pushes and /hex/controller/super_twisting no longer exist, the second report
printed no push (push_interaction's first push is at 15 s, inside the 16 s), and
/hex/controller/feedback_linearization does. Usage: params_leak_test.py"""
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time


def launch_path(name):
    """The file of `roslaunch aerial_phri NAME`, by its full path: under ctest the package is
    found twice (install space and source tree), which `roslaunch PKG FILE` refuses."""
    pkg = subprocess.check_output(["rospack", "find", "aerial_phri"], universal_newlines=True).strip()
    return os.path.join(pkg, "launch", name)


def free_port():
    s = socket.socket()
    s.bind(("", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def main():
    env = dict(os.environ)
    port = free_port()
    env["ROS_MASTER_URI"] = "http://localhost:%d" % port
    env["ROS_HOME"] = tempfile.mkdtemp(prefix="params_leak_")
    out_dir = os.path.join(env["ROS_HOME"], "output")
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)

    def rosparam(*args):
        return subprocess.run(["rosparam"] + list(args), env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True)

    def launch(*args):
        cmd = ["roslaunch", launch_path(args[0])] + list(args[1:]) + ["output_dir:=" + out_dir]
        print("$ " + " ".join(cmd))
        p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True, start_new_session=True)
        try:
            out, _ = p.communicate(timeout=240)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGINT)
            out, _ = p.communicate()
            out += "\n(stopped after 240 s)"
        return out

    try:
        for _ in range(100):
            if rosparam("list").returncode == 0:
                break
            time.sleep(0.2)
        print("requirement: parameters of an earlier run on the same master do not leak into the next")
        launch("push_interaction.launch", "duration:=3")
        first = {k: rosparam("get", k).returncode == 0 for k in
                 ("/report/pushes", "/hex/controller/super_twisting")}
        print("after run 1: %s" % ", ".join("%s %s" % (k, "set" if v else "absent") for k, v in first.items()))
        out = launch("hover_and_reorient.launch", "duration:=16")
        report = [l for l in out.splitlines() if "===" in l or "deviation" in l or "push t=" in l]
        print("\n".join(report))
        fails = []
        if not all(first.values()):
            fails.append("run 1 did not set the parameters this test looks for: %s" % first)
        for k in ("/report/pushes", "/hex/controller/super_twisting"):
            if rosparam("get", k).returncode == 0:
                fails.append("%s leaked from run 1 into run 2" % k)
        if rosparam("get", "/hex/controller/feedback_linearization").returncode != 0:
            fails.append("run 2 did not load /hex/controller/feedback_linearization")
        if not any("===" in l for l in report):
            fails.append("run 2's report printed nothing")
        if any("push t=" in l for l in report):
            fails.append("run 2's report printed pushes that never happened")
        for f in fails:
            print("FAIL: " + f)
        print("ok: no parameter of run 1 left after run 2" if not fails else "FAIL")
        return 1 if fails else 0
    finally:
        os.killpg(core.pid, signal.SIGINT)
        core.wait()


if __name__ == "__main__":
    sys.exit(main())
