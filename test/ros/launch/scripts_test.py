#!/usr/bin/python3
"""The scenario scripts tell the truth (issue "the researcher's bench", "Reports that tell the
truth"), one case per ctest (cmake/launch_tests.cmake):

  scripts_test.py run_scenario_error SRC  scripts/run_scenario.sh flight law:=foo: exits non-zero
                                          and prints roslaunch's own error ("law:=foo is not a
                                          control law; valid: ...")
  scripts_test.py run_scenario_clean SRC  scripts/run_scenario.sh hover_and_reorient duration:=12:
                                          exits 0 with the report printed, ends by itself, and the
                                          log holds no "REQUIRED process [report...] has died!"
                                          (the report ends the launch like Ctrl-C)
  scripts_test.py screenshot_paths SRC    scripts/screenshot_rviz.sh --dry-run: OUT relative to the
                                          caller's directory; an existing file in docs/ is refused
                                          (exit 2) unless --docs or --force

Each run_scenario.sh gets a private ROS_HOME and OUTPUT_DIR (and its own master on a free port)."""
import os
import subprocess
import sys
import tempfile


def run(cmd, cwd=None, env=None, timeout=360):
    print("$ " + " ".join(cmd) + ("   (in %s)" % cwd if cwd else ""))
    p = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       universal_newlines=True, timeout=timeout)
    print(p.stdout[-4000:])
    return p.returncode, p.stdout


def scenario_env():
    env = dict(os.environ)
    home = tempfile.mkdtemp(prefix="scripts_test_")
    env.update(ROS_HOME=home, OUTPUT_DIR=os.path.join(home, "output"))
    return env


def run_scenario_error(src):
    rc, out = run(["bash", os.path.join(src, "scripts/run_scenario.sh"), "flight", "law:=foo"], env=scenario_env())
    want = "law:=foo is not a control law; valid: feedback_linearization"
    print("requirement: a failed scenario prints roslaunch's own error and exits non-zero")
    ok = rc != 0 and want in out
    print("%s: exit code %d, roslaunch's message %s" % ("ok" if ok else "FAIL", rc, "printed" if want in out else
                                                         "missing"))
    return 0 if ok else 1


def run_scenario_clean(src):
    env = scenario_env()
    rc, out = run(["bash", os.path.join(src, "scripts/run_scenario.sh"), "hover_and_reorient", "duration:=12"],
                  env=env)
    log = open(os.path.join(env["OUTPUT_DIR"], "hover_and_reorient.log")).read()
    fails = []
    if rc != 0:
        fails.append("exit code %d" % rc)
    if "=== /hex: hover_and_reorient_feedback_linearization" not in out:
        fails.append("no report printed")
    if "REQUIRED process" in log or "has died" in log:
        fails.append("the log says: %s" % [line for line in log.splitlines() if "REQUIRED" in line or "died" in line])
    print("requirement: a successful scenario ends by itself, quietly (no red REQUIRED process [report] has died!)")
    print("%s%s" % ("ok" if not fails else "FAIL: ", "; ".join(fails)))
    return 1 if fails else 0


def screenshot_paths(src):
    script = os.path.join(src, "scripts/screenshot_rviz.sh")
    caller = tempfile.mkdtemp(prefix="screenshot_caller_")
    docs_png = os.path.realpath(os.path.join(src, "docs/screenshot_hexarotor.png"))
    fails = []

    def expect(args, code, path):
        rc, out = run(["bash", script, "--dry-run"] + args, cwd=caller)
        text = "would write " + path if path else "not overwritten"
        if rc != code or text not in out:
            fails.append("%s: exit %d (want %d), want '%s'" % (" ".join(args) or "(no args)", rc, code, text))

    expect([], 0, os.path.join(caller, "screenshot_hexarotor.png"))
    expect(["out.png"], 0, os.path.join(caller, "out.png"))
    expect(["sub/out.png"], 0, os.path.join(caller, "sub/out.png"))
    expect([docs_png], 2, None)
    expect([os.path.relpath(docs_png, caller)], 2, None)
    expect(["--force", docs_png], 0, docs_png)
    expect(["--docs"], 0, docs_png)
    print("requirement: OUT relative to the caller's directory; docs/ never overwritten unless --docs/--force")
    print("ok" if not fails else "FAIL: " + "; ".join(fails))
    return 1 if fails else 0


if __name__ == "__main__":
    case, src = sys.argv[1], sys.argv[2]
    sys.exit({"run_scenario_error": run_scenario_error, "run_scenario_clean": run_scenario_clean,
              "screenshot_paths": screenshot_paths}[case](src))
