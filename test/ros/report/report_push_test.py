#!/usr/bin/python3
"""The scenario report from a C++-recorded bag, and plot_run on that bag (report_push.test).

Requirements (issue: scenario reports read their figures from the bag of the lockstep recorder;
plot_run tested on a bag a test records, its PNGs with the expected panels):
- the bag holds every state t_0 ... t_N exactly once (the recorder is a lockstep participant);
- the report's figures match physics: a 1.5 N push held 8 s moves the compliant hexarotor (K 30
  N/m) by F/K = 50 mm within 5 % (mean of the push's last 0.5 s; admittance_hexarotor.test's
  margin), the shaped reference within 5 % too, and the observer's estimate is within 10 % of
  the true force (hexarotor_observer.test's margin);
- plot_run BAG writes the tracking figure (6 panels: position, orientation, linear and angular
  velocity, position error in mm, orientation error in mrad), the rotor speeds with the URDF's
  limits and the wrench figure with force (N) and torque (N m) on separate axes, pushes marked,
  references drawn, every axis with its unit; and a CSV whose header carries units."""
import csv
import glob
import json
import os
import re
import subprocess
import sys
import time
import unittest
import xml.etree.ElementTree as ET

import rosbag
import rospy
import rostest

PKG = "aerial_phri"


def find_plot_run():
    """The installed plot_run (catkin_install_python), else the one in the source tree."""
    here = os.path.dirname(os.path.realpath(__file__))
    candidates = [os.path.join(here, "..", "..", "..", "scripts", "plot_run")]
    try:
        import roslib.packages
        candidates = roslib.packages.find_node(PKG, "plot_run") + candidates
    except Exception:
        pass
    for c in candidates:
        if os.path.isfile(c):
            return os.path.realpath(c)
    return None


T_START = time.time()


def wait_for_report(test):
    """The report's JSON of this run (written last, after the bag, the CSV and the plots)."""
    path = os.path.join(rospy.get_param("~out"), rospy.get_param("~name") + "_report.json")
    fresh = lambda: os.path.exists(path) and os.path.getmtime(path) >= T_START - 1.0  # noqa: E731
    wall0 = time.time()
    while not fresh() and not rospy.is_shutdown() and time.time() - wall0 < 240.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
        time.sleep(0.1)
    test.assertTrue(fresh(), "the report wrote no %s" % path)
    time.sleep(0.2)
    with open(path) as f:
        return json.load(f)


class ReportPush(unittest.TestCase):
    def test_report_and_plots(self):
        out = rospy.get_param("~out")
        name = rospy.get_param("~name")
        duration = float(rospy.get_param("~duration"))
        period = float(rospy.get_param("~period"))
        F = float(rospy.get_param("~force"))
        K = float(rospy.get_param("~stiffness"))
        urdf = rospy.get_param("~urdf")
        report_json = os.path.join(out, name + "_report.json")
        rep = wait_for_report(self)
        print("[report_push] %.1f s sim recorded in %.1f s wall by the C++ recorder (%s)" %
              (rep["sim_time"], rep["wall_time_s"], report_json))

        # Every state once: t_0 ... t_N at the control period (the recorder closes at duration).
        stamps = []
        with rosbag.Bag(rep["bag"]) as bag:
            for _, m, _ in bag.read_messages(topics=["/hex/odometry"]):
                stamps.append(m.header.stamp.to_nsec())
        n = int(round(duration / period))
        expected = [k * int(round(period * 1e9)) for k in range(n + 1)]
        print("  bag: %d states (requirement: all %d, t_0 ... t_N once each)" % (len(stamps), len(expected)))
        self.assertEqual(stamps, expected, "states missing, repeated or out of order in the bag")
        self.assertEqual(rep["states"], len(expected))

        # Physics: displacement vs F/K, estimate vs truth.
        self.assertEqual(len(rep["pushes"]), 1)
        p = rep["pushes"][0]
        d_veh, d_ref = p["displacement_vehicle_m"][0], p["displacement_reference_m"][0]
        f_k = p["f_over_k_m"][0]
        f_true, f_est = p["true_force_W"][0], p["estimated_wrench_B"][0]
        print("  push %.1f N world x, K %.0f N/m: vehicle %.2f mm, shaped reference %.2f mm, F/K %.2f mm "
              "(requirement F/K = %.1f mm within 5 %%)" % (F, K, 1000 * d_veh, 1000 * d_ref, 1000 * f_k,
                                                          1000 * F / K))
        print("  force: true %.3f N, estimate (body x) %.3f N (requirement within 10 %%)" % (f_true, f_est))
        self.assertLess(abs(f_true - F), 0.02 * F, "the simulator's true force is not the pushed one")
        self.assertLess(abs(d_veh - F / K), 0.05 * F / K)
        self.assertLess(abs(d_ref - F / K), 0.05 * F / K)
        self.assertLess(abs(f_est - f_true), 0.10 * F)
        self.assertLess(p["peak_deviation_m"], 1.05 * F / K + 0.005, "overshoot beyond critical damping")

        # The report's own figures exist (absolute paths, as printed).
        for path in rep["figures"] + [rep["csv"], rep["bag"]]:
            self.assertTrue(os.path.isabs(path) and os.path.getsize(path) > 0, path)

        # plot_run on the bag, into another directory.
        plot_run = find_plot_run()
        self.assertIsNotNone(plot_run, "plot_run not found")
        pdir = os.path.join(out, "plot_run")
        for old in glob.glob(os.path.join(pdir, "*")):
            os.remove(old)
        res = subprocess.run(["/usr/bin/python3", plot_run, rep["bag"], "--out", pdir], capture_output=True,
                             text=True, timeout=120)
        print(res.stdout + res.stderr)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(os.path.join(pdir, "manifest.json")) as f:
            man = json.load(f)
        self.assertEqual(len(man["runs"]), 1)
        figs = {os.path.basename(fg["file"]): fg for fg in man["runs"][0]["figures"]}
        self.assertEqual(sorted(figs), sorted([name + ".png", name + "_rotors.png", name + "_wrench.png"]))
        for fname, fg in figs.items():
            with open(fg["file"], "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", fname)
            self.assertTrue(fg["title"], fname + ": no title")
            for ax in fg["axes"]:
                self.assertRegex(ax["ylabel"], r"\[[^\]]+\]", "%s: y axis without a unit" % fname)
                self.assertTrue(ax["title"], fname + ": an axis without a title")
                self.assertTrue(ax["legend"], "%s/%s: no legend" % (fname, ax["title"]))
        units = [ax["ylabel"] for ax in figs[name + ".png"]["axes"]]
        print("  tracking panels: %s" % "; ".join("%s (%s)" % (a["title"], a["ylabel"])
                                                    for a in figs[name + ".png"]["axes"]))
        for unit in ("[m]", "[rad]", "[m/s]", "[rad/s]", "[mm]", "[mrad]"):
            self.assertTrue(any(u.endswith(unit) for u in units), "tracking figure: no %s panel" % unit)
        track = figs[name + ".png"]["axes"]
        self.assertTrue(any("nominal ref" in l for l in track[0]["legend"]), "position reference not drawn")
        self.assertTrue(any("nominal ref" in l for l in track[1]["legend"]), "orientation reference not drawn")
        self.assertIn("push", track[0]["legend"], "push not marked")
        wrench = figs[name + "_wrench.png"]["axes"]
        self.assertEqual([a["ylabel"] for a in wrench], ["force [N]", "torque [N m]"])
        self.assertTrue(any("estimate" in l for l in wrench[0]["legend"]) and
                        any("true" in l for l in wrench[0]["legend"]))
        self.assertIn("push", wrench[0]["legend"])
        # Rotor limits from the URDF the report stored in the bag.
        mr = [e for e in ET.parse(urdf).getroot().iter() if e.tag.endswith("}multirotor")][0]
        w_max = float(mr.get("omega_max"))
        rot = figs[name + "_rotors.png"]["axes"][0]["legend"]
        self.assertTrue(any(("omega_max %.0f rad/s" % w_max) in l for l in rot), rot)
        self.assertEqual(sum(1 for l in rot if l.endswith("command")), 6)
        # CSV: one row per state, units in every column name.
        with open(man["runs"][0]["csv"]) as f:
            rows = list(csv.reader(f))
        self.assertTrue(all(re.search(r"\[[^\]]+\]$", h) for h in rows[0]), rows[0])
        self.assertEqual(len(rows) - 1, len(expected))

    def test_plot_run_refuses_bad_input(self):
        """A missing file, a file that is not a bag, a bad --urdf and a namespace the bag does not
        hold each end plot_run with exit code 2 and a message naming the culprit, never a trace."""
        plot_run = find_plot_run()
        self.assertIsNotNone(plot_run, "plot_run not found")
        out = rospy.get_param("~out")
        os.makedirs(out, exist_ok=True)
        junk = os.path.join(out, "not_a_bag.bag")
        with open(junk, "w") as f:
            f.write("hello\n")
        bag = wait_for_report(self)["bag"]  # a good bag for the last two cases
        cases = [([os.path.join(out, "missing.bag")], "no such file"),
                 ([junk], "cannot read"),
                 ([bag, "--urdf", junk], "--urdf"),
                 ([bag, "--ns", "nobody"], "no <ns>/odometry")]
        for args, message in cases:
            res = subprocess.run(["/usr/bin/python3", plot_run] + args + ["--out", os.path.join(out, "bad")],
                                 capture_output=True, text=True, timeout=60)
            print("  plot_run %s -> exit %d: %s" % (" ".join(os.path.basename(a) for a in args), res.returncode,
                                                    res.stderr.strip()))
            self.assertEqual(res.returncode, 2, res.stderr)
            self.assertIn(message, res.stderr)
            self.assertNotIn("Traceback", res.stderr)


if __name__ == "__main__":
    rospy.init_node("report_push_test")
    rostest.rosrun(PKG, "report_push", ReportPush, sys.argv)
