#!/usr/bin/python3
"""Launch-argument validation, one case per ctest (cmake/launch_tests.cmake): plain `roslaunch
aerial_phri FILE ARGS` with a bad argument must exit non-zero before any node starts and name the
argument with its valid values (launch/include/validate_args.launch). Each run gets its own
ROS_MASTER_URI on a free port, so a launch that wrongly starts cannot disturb anything; it is
stopped after a timeout and the case fails.

  launch_args_test.py CASE        one case of CASES below
  launch_args_test.py lists SRC   the valid-value lists match urdf/*.urdf, config/<vehicle>_<law>.yaml
                                  and config/timeline_*.yaml of the source tree SRC
  launch_args_test.py defaults    every shipped launch file parses with its defaults (roslaunch --nodes)
"""
import glob
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import xml.dom.minidom

# case: (launch file, arguments, what the message must contain)
CASES = {
    "bad_vehicle_sim": ("sim.launch", ["vehicle:=nonexistent"],
                        "vehicle:=nonexistent is not a vehicle; valid: hexarotor_tilted | octorotor_tilted | "
                        "crazyflie_x | crazyflie_plus"),
    "bad_vehicle_push": ("push_interaction.launch", ["vehicle:=nonexistent"],
                         "vehicle:=nonexistent is not a vehicle; valid: hexarotor_tilted"),
    "bad_vehicle_interaction": ("interaction.launch", ["vehicle:=hexarotr"],
                                "vehicle:=hexarotr is not a vehicle; valid: hexarotor_tilted"),
    "bad_law": ("flight.launch", ["law:=foo"],
                "law:=foo is not a control law; valid: feedback_linearization | super_twisting | cascaded_pid | "
                "geometric"),
    "quad_fully_actuated_law": ("interaction.launch", ["vehicle:=crazyflie_x", "law:=super_twisting"],
                                "law:=super_twisting needs a fully-actuated vehicle (hexarotor_tilted | "
                                "octorotor_tilted): crazyflie_x is a quadrotor, its thrust is along body z only; "
                                "its laws: cascaded_pid | geometric"),
    "hex_quadrotor_law": ("hover_and_reorient.launch", ["law:=geometric"],
                          "law:=geometric is for quadrotors; hexarotor_tilted is fully actuated, its laws: "
                          "feedback_linearization | super_twisting"),
    "bad_rotors": ("sim.launch", ["rotors:=hovr"],
                   "rotors:=hovr is not valid; valid: hover | [] (stopped) | [w1, w2, ...]"),
    "bad_observer": ("flight.launch", ["observer:=kalman"],
                     "observer:=kalman is not an observer; valid: momentum | acceleration | none"),
    "bad_timeline": ("flight.launch", ["timeline:=hovr"],
                     "timeline:=hovr is not a timeline (config/timeline_NAME.yaml); valid: hover |"),
    "bad_boolean": ("flight.launch", ["noise:=yes"], "noise:=yes: not a boolean; valid: true | false"),
    "bad_realtime": ("crazyflie.launch", ["realtime:=yes"],
                     "realtime:=yes is not valid; valid: false (lockstep, as fast as it goes) | true = paced "
                     "(lockstep held to the wall clock at real_time_factor) | free"),
    "bad_real_time_factor": ("interaction.launch", ["real_time_factor:=-1"],
                             "real_time_factor:=-1 is not valid; valid: a number in (0, 1000]"),
    "bad_number": ("push_interaction.launch", ["duration:=-5"], "duration:=-5: must be a finite number > 0"),
    "bad_transport": ("mavlink_bridge.launch", ["transport:=tcp"], "transport:=tcp is not valid; valid: udp | serial"),
    "bad_executor": ("flight.launch", ["executor:=fast"], "executor:=fast is not valid; valid: inline | threads"),
    "inline_realtime": ("flight.launch", ["realtime:=free", "executor:=inline"], "executor:=inline needs lockstep"),
    "bad_ns_absolute": ("interaction.launch", ["ns:=/hex2"],
                        "ns:=/hex2 must be relative (no leading /): a launch puts its vehicle under the namespace it "
                        "runs in (ROS_NAMESPACE, default /); use ns:=hex2"),
    "bad_ns_name": ("flight.launch", ["ns:=hex-2"],
                    "ns:=hex-2 is not a valid vehicle namespace: one ROS name of letters, digits and _, starting "
                    "with a letter"),
    "bad_ns_haptic": ("haptic.launch", ["ns:=2hex"], "ns:=2hex is not a valid vehicle namespace"),
    "bad_session": ("hover_and_reorient.launch", ["session:=shared"], "session:=shared is not valid; valid: master"),
    "bad_quad_slot": ("quad_vs_hex.launch", ["quad:=hexarotor_tilted"],
                      "quad:=hexarotor_tilted is not a quadrotor; valid: crazyflie_x | crazyflie_plus"),
}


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


def run_case(name):
    launch, args, expected = CASES[name]
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://localhost:%d" % free_port()
    env["ROS_HOME"] = tempfile.mkdtemp(prefix="launch_args_")
    cmd = ["roslaunch", launch_path(launch)] + args
    print("requirement: a bad launch argument stops roslaunch with a non-zero exit code and lists the valid values")
    print("$ " + " ".join(cmd))
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         start_new_session=True, universal_newlines=True)
    try:
        out, _ = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGINT)
        out, _ = p.communicate()
        print(out[-3000:])
        print("FAIL: roslaunch %s %s did not stop within 60 s (the bad argument was accepted)" %
              (launch, " ".join(args)))
        return 1
    print(out[-3000:])
    ok = True
    if p.returncode == 0:
        print("FAIL: exit code 0 (want non-zero)")
        ok = False
    if expected not in out:
        print("FAIL: the message does not contain: %s" % expected)
        ok = False
    if "process[" in out:  # roslaunch prints process[name-N]: started ... for every node it starts
        print("FAIL: nodes were started before the argument was rejected")
        ok = False
    print("%s: exit code %d, message %s" % ("ok" if ok else "FAIL", p.returncode,
                                            "found" if expected in out else "missing"))
    return 0 if ok else 1


def launch_lists(src):
    """The value lists of launch/include/validate_args.launch."""
    doc = xml.dom.minidom.parse(os.path.join(src, "launch/include/validate_args.launch"))
    return {a.getAttribute("name"): a.getAttribute("value").split()
            for a in doc.getElementsByTagName("arg") if a.hasAttribute("value")
            and "$(" not in a.getAttribute("value")}


def check_lists(src):
    """The lists cannot rot: every vehicle has a URDF and every URDF is listed; each vehicle's laws
    are exactly its config/<vehicle>_<law>.yaml files; every timeline has its file and vice versa."""
    lists = launch_lists(src)
    fails = []
    vehicles = set(lists["quadrotors"] + lists["fully_actuated"])
    urdfs = {os.path.basename(f)[:-5] for f in glob.glob(os.path.join(src, "urdf/*.urdf"))}
    if vehicles != urdfs:
        fails.append("vehicles %s != urdf/*.urdf %s" % (sorted(vehicles), sorted(urdfs)))
    all_laws = lists["quadrotor_laws"] + lists["fully_actuated_laws"]
    for v in sorted(vehicles):
        want = set(lists["quadrotor_laws"] if v in lists["quadrotors"] else lists["fully_actuated_laws"])
        have = {law for law in all_laws if os.path.exists(os.path.join(src, "config/%s_%s.yaml" % (v, law)))}
        if want != have:
            fails.append("%s: laws %s but config/%s_<law>.yaml exist for %s" % (v, sorted(want), v, sorted(have)))
        for part in ("observer", "admittance"):
            if not os.path.exists(os.path.join(src, "config/%s_%s.yaml" % (v, part))):
                fails.append("%s: config/%s_%s.yaml is missing" % (v, v, part))
    timelines = set(lists["timelines"])
    files = {os.path.basename(f)[len("timeline_"):-5] for f in glob.glob(os.path.join(src, "config/timeline_*.yaml"))}
    if timelines != files:
        fails.append("timelines %s != config/timeline_*.yaml %s" % (sorted(timelines), sorted(files)))
    # Every file in launch/ (not launch/include/) checks its arguments through validate_args.launch.
    for f in sorted(glob.glob(os.path.join(src, "launch/*.launch"))):
        text = open(f).read()
        if "validate_args.launch" not in text and not re.search(r'launch/(flight|sim)\.launch', text):
            fails.append("%s neither includes validate_args.launch nor flight.launch/sim.launch" % f)
    for f in fails:
        print("FAIL: " + f)
    print("%d vehicles, %d timelines, laws per vehicle checked against urdf/ and config/: %s" %
          (len(vehicles), len(timelines), "ok" if not fails else "%d mismatches" % len(fails)))
    return 1 if fails else 0


def check_defaults(src):
    fails = 0
    for f in sorted(glob.glob(os.path.join(src, "launch/*.launch"))):
        p = subprocess.run(["roslaunch", "--nodes", f], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=60)
        print("%s: %s (%s)" % (os.path.basename(f), "ok" if p.returncode == 0 else "FAIL",
                               ", ".join(p.stdout.split())[:200]))
        fails += p.returncode != 0
    return 1 if fails else 0


if __name__ == "__main__":
    if sys.argv[1] == "lists":
        sys.exit(check_lists(sys.argv[2]))
    if sys.argv[1] == "defaults":
        sys.exit(check_defaults(sys.argv[2]))
    sys.exit(run_case(sys.argv[1]))
