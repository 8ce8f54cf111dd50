#!/usr/bin/python3
"""push_teleop by hand, both front ends at once (push_teleop.test; docs/push_teleop.md). Paced
lockstep at 2 x real time; every figure below comes from the bag the C++ lockstep_recorder wrote
(every state, lossless), each push time from the simulator's push/applied.

The keyboard tool runs on a pseudo-terminal (python pty): from 12 s (after the observer's tare)
'w' pushes world +x by one step (default 0.05 m g = 1.43 N); the marker tool gets MOUSE_DOWN and a
POSE_UPDATE 5 cm along world +y through its feedback topic (default gain m g per metre: 1.43 N).
Requirements and checks:
- each front end is its own source (/hex/push_keyboard, /hex/push_marker), its pushes stamped
  zero ("now") and applied at their arrival (push/applied);
- the vehicle moves as F/K predicts (admittance K from config/hexarotor_tilted_admittance.yaml):
  the mean displacement from the nominal reference over the last second of 8 s of pushing is
  F_x/K and F_y/K within 5 % each (admittance_hexarotor.test's margin);
- wrench/true is the sum of both sources' pushes (|F| within 1e-6 N, the norm: the pushes are in
  world, wrench/true in body); the keyboard's second 'w' (2 steps) replaces only its own push; its
  release (space) leaves the marker's; the marker's mouse-up releases the rest;
- the keyboard's status line shows the applied time;
- plot_run's shading (aerial_phri_plots push_spans, what plot_run draws) starts at each applied
  time and the first state whose wrench/true carries the push (the mean over [t_k - T, t_k)) is
  within one period T after it; plot_run draws the bag.
"""
import math
import os
import pty
import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest
import yaml
from aerial_phri.msg import AppliedPush, Push
from std_msgs.msg import String
from visualization_msgs.msg import InteractiveMarkerFeedback

PERIOD = 0.002  # s, the control period (config/sim.yaml control_rate 500 Hz)
T_PUSH = 12.0  # s sim: after the observer's automatic tare (~9 s) and the admittance's engagement
# s sim both hands push before the steady displacement is measured (its last second): the
# observer's estimate converges slowly (97 % of the push after 4 s, 1.39 of 1.43 N), as in
# admittance_hexarotor.test (its 8 s push, measured in the last second).
HOLD = 8.0


def find_script(name):
    import roslib.packages
    here = os.path.dirname(os.path.realpath(__file__))
    for c in roslib.packages.find_node("aerial_phri", name) + [os.path.join(here, "..", "..", "..", "scripts", name)]:
        if os.path.isfile(c):
            return os.path.realpath(c)
    return None


def wait_sim(t, wall_limit=120.0):
    deadline = time.time() + wall_limit
    while not rospy.is_shutdown() and rospy.Time.now().to_sec() < t and time.time() < deadline:
        time.sleep(0.01)
    return rospy.Time.now().to_sec() >= t


class Pty(object):
    """A process on a pseudo-terminal: keys in, its screen out."""

    def __init__(self, cmd):
        self.master, slave = pty.openpty()
        self.proc = subprocess.Popen(cmd, stdin=slave, stdout=slave, stderr=slave, close_fds=True)
        os.close(slave)
        self.out = ""
        self.lock = threading.Lock()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        while True:
            try:
                data = os.read(self.master, 4096)
            except OSError:
                return
            if not data:
                return
            with self.lock:
                self.out += data.decode("utf-8", "replace")

    def key(self, k):
        os.write(self.master, k.encode())

    def text(self):
        with self.lock:
            return self.out

    def wait_for(self, needle, wall=30.0):
        deadline = time.time() + wall
        while time.time() < deadline:
            if needle in self.text():
                return True
            time.sleep(0.05)
        return False


class PushTeleopTest(unittest.TestCase):
    def setUp(self):
        self.applied = []  # AppliedPush messages, in order
        self.sent = []  # (source, stamp s) of every Push on /hex/push
        self.cond = threading.Condition()
        rospy.Subscriber("/hex/push/applied", AppliedPush, self.on_applied, queue_size=100)
        rospy.Subscriber("/hex/push", Push, lambda m: self.sent.append(
            (m._connection_header["callerid"], m.header.stamp.to_sec())), queue_size=100)
        self.done = []
        rospy.Subscriber("/hex/recorder/done", String, lambda m: self.done.append(m.data))
        self.fb = rospy.Publisher("/hex/push_marker/feedback", InteractiveMarkerFeedback, queue_size=10)

    def on_applied(self, m):
        with self.cond:
            self.applied.append(m)
            self.cond.notify_all()

    def wait_applied(self, source, n_before, wall=30.0):
        """The first push/applied from source after the first n_before messages."""
        deadline = time.time() + wall
        with self.cond:
            while time.time() < deadline:
                for m in self.applied[n_before:]:
                    if m.source == source:
                        return m
                self.cond.wait(0.1)
        self.fail("no push/applied from %s" % source)

    def feedback(self, event, y=0.0):
        f = InteractiveMarkerFeedback()
        f.header.frame_id = "world"
        f.client_id = "/push_teleop_test"
        f.marker_name = "push"
        f.control_name = "push_y"
        f.event_type = event
        f.pose.position.x, f.pose.position.y, f.pose.position.z = 0.0, y, 1.0
        f.pose.orientation.w = 1.0
        self.fb.publish(f)

    def test_push_teleop(self):
        # The keyboard front end is driven through a pseudo-terminal; a root without /dev/pts (a
        # minimal chroot) has none to give, which says nothing about the tool: skip, naming why.
        try:
            master, slave = pty.openpty()
            os.close(master)
            os.close(slave)
        except OSError as e:
            self.skipTest("no pseudo-terminal on this machine (%s; is /dev/pts mounted?): the keyboard "
                          "front end cannot be driven" % e)
        out = rospy.get_param("~out")
        stop_after = float(rospy.get_param("~stop_after"))
        K = [float(k) for k in yaml.safe_load(open(rospy.get_param("~admittance_config")))["stiffness"]]
        kb = "/hex/push_keyboard"
        mk = "/hex/push_marker"
        script = find_script("push_teleop")
        self.assertIsNotNone(script)
        term = Pty(["/usr/bin/python3", script, "__ns:=hex"])
        try:
            self.assertTrue(term.wait_for("space", 60.0), "no key help on the terminal:\n" + term.text())
            deadline = time.time() + 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
            while self.fb.get_num_connections() == 0 and time.time() < deadline:
                time.sleep(0.05)
            self.assertTrue(wait_sim(T_PUSH), "sim time did not reach %.1f s" % T_PUSH)

            # 1. Both hands push.
            n = len(self.applied)
            term.key("w")
            self.feedback(InteractiveMarkerFeedback.MOUSE_DOWN, 0.0)
            self.feedback(InteractiveMarkerFeedback.POSE_UPDATE, 0.05)
            a_kb1, a_mk1 = self.wait_applied(kb, n), self.wait_applied(mk, n)
            t0 = max(a_kb1.stamp.to_sec(), a_mk1.stamp.to_sec())
            self.assertTrue(term.wait_for("acting since t=%.3f s" % a_kb1.stamp.to_sec(), 30.0),
                            "status line:\n" + term.text()[-400:])
            self.assertTrue(wait_sim(t0 + HOLD))
            # 2. The keyboard pushes harder: only its own push changes.
            n = len(self.applied)
            term.key("w")
            a_kb2 = self.wait_applied(kb, n)
            self.assertTrue(wait_sim(a_kb2.stamp.to_sec() + 0.3))
            # 3. The keyboard lets go; the marker still pushes.
            n = len(self.applied)
            term.key(" ")
            a_kb3 = self.wait_applied(kb, n)
            self.assertTrue(term.wait_for("released at t=%.3f s" % a_kb3.stamp.to_sec(), 30.0))
            self.assertTrue(wait_sim(a_kb3.stamp.to_sec() + 0.3))
            # 4. Mouse-up: the marker lets go.
            n = len(self.applied)
            self.feedback(InteractiveMarkerFeedback.MOUSE_UP, 0.05)
            a_mk2 = self.wait_applied(mk, n)
            self.assertTrue(wait_sim(a_mk2.stamp.to_sec() + 0.3))
            term.key("q")
            term.proc.wait(timeout=30.0)
            self.assertEqual(term.proc.returncode, 0, term.text()[-400:])
        finally:
            if term.proc.poll() is None:
                term.proc.kill()
        t_end = a_mk2.stamp.to_sec() + 0.3
        self.assertLess(t_end, stop_after, "the sequence did not fit in the recorded %.0f s" % stop_after)
        deadline = time.time() + 120.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while not self.done and time.time() < deadline:
            time.sleep(0.1)
        self.assertTrue(self.done, "the recorder did not close its bag")
        bag = self.done[0]

        ts = dict(kb1=a_kb1, mk1=a_mk1, kb2=a_kb2, kb3=a_kb3, mk2=a_mk2)
        print("\n[push_teleop] push/applied (sim time it acts from):")
        for k, a in ts.items():
            print("  %s %-18s %-8s t = %.3f s force (%.4f, %.4f, %.4f) N %s" % (
                k, a.source, a.event, a.stamp.to_sec(), a.force.x, a.force.y, a.force.z, a.frame_id))
        # Sources and stamps: zero ("now") as sent, applied at arrival.
        sources = sorted({c for c, _ in self.sent})
        print("  sources on /hex/push: %s; stamps as sent: %s" % (sources, sorted({s for _, s in self.sent})))
        self.assertEqual(sources, [kb, mk])
        self.assertTrue(all(s == 0.0 for _, s in self.sent))
        self.assertTrue(all(a.event == "accepted" for a in ts.values()))
        self.assertGreaterEqual(a_kb1.stamp.to_sec(), T_PUSH)
        Fx, Fy = a_kb1.force.x, a_mk1.force.y
        step = 0.05 * 2.925 * 9.81  # the keyboard's default step, 0.05 m g (URDF mass 2.925 kg)
        gain = 2.925 * 9.81  # the marker's default gain, m g per metre
        print("  keyboard: one step %.4f N (0.05 m g = %.4f N); marker: 5 cm drag %.4f N (m g per m x 0.05 m = %.4f N)"
              % (Fx, step, Fy, gain * 0.05))
        self.assertAlmostEqual(Fx, step, delta=1e-6)
        self.assertAlmostEqual(Fy, gain * 0.05, delta=1e-6)
        self.assertAlmostEqual(a_kb2.force.x, 2 * step, delta=1e-6)
        self.assertEqual((a_kb3.force.x, a_mk2.force.y), (0.0, 0.0))

        # The plotting module plot_run imports (the source tree's: devel space holds exec wrappers).
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "..", "scripts"))
        import aerial_phri_plots as plots
        runs, _ = plots.read_bag(bag, ["/hex"])
        run = runs["/hex"]
        rows = run.rows()
        print("  bag %s: %d states, %d push/applied" % (bag, len(rows), len(run.applied)))

        # F/K: the mean displacement from the nominal reference over the pushes' 5th second.
        win = [r for r in rows if t0 + HOLD - 1.0 <= r["t"] <= t0 + HOLD]
        self.assertGreater(len(win), 400)
        dx = sum(r["p"][0] - r["nom"][0][0] for r in win) / len(win)
        dy = sum(r["p"][1] - r["nom"][0][1] for r in win) / len(win)
        dz = sum(r["p"][2] - r["nom"][0][2] for r in win) / len(win)
        print("  displacement over [%.2f, %.2f] s: x %.2f mm (keyboard, F/K = %.2f mm +- 5 %%), y %.2f mm (marker, "
              "F/K = %.2f mm +- 5 %%), z %.2f mm" % (t0 + HOLD - 1.0, t0 + HOLD, 1000 * dx, 1000 * Fx / K[0], 1000 * dy,
                                                    1000 * Fy / K[1], 1000 * dz))
        self.assertLess(abs(dx - Fx / K[0]), 0.05 * Fx / K[0])
        self.assertLess(abs(dy - Fy / K[1]), 0.05 * Fy / K[1])

        # wrench/true is the sum of both sources (norm; each state's mean over [t_k - T, t_k)).
        def norms(t_a, t_b):
            return [math.sqrt(sum(x * x for x in r["true"][:3])) for r in rows if t_a + PERIOD <= r["t"] <= t_b]
        phases = [("both: keyboard 1 step + marker", a_kb1, t0, a_kb2.stamp.to_sec(), math.hypot(Fx, Fy)),
                  ("keyboard 2 steps (replaced its own) + marker", a_kb2, a_kb2.stamp.to_sec(), a_kb3.stamp.to_sec(),
                   math.hypot(2 * Fx, Fy)),
                  ("marker only (keyboard released)", a_kb3, a_kb3.stamp.to_sec(), a_mk2.stamp.to_sec(), abs(Fy)),
                  ("none (marker released)", a_mk2, a_mk2.stamp.to_sec(), t_end, 0.0)]
        for what, _, t_a, t_b, want in phases:
            got = norms(t_a, t_b)
            self.assertTrue(got, what)
            err = max(abs(g - want) for g in got)
            print("  wrench/true |F| over (%.3f, %.3f] s, %s: %.6f N expected, max error %.2e N over %d states "
                  "(requirement 1e-6 N)" % (t_a + PERIOD, t_b, what, want, err, len(got)))
            self.assertLess(err, 1e-6)

        # plot_run's shading: at the applied times, and the pushes act from there (within one period).
        spans = run.push_spans()
        print("  shaded: %s" % ["%.3f-%.3f %s" % s for s in spans])
        want = sorted([(a_kb1.stamp.to_sec(), a_kb2.stamp.to_sec(), kb), (a_mk1.stamp.to_sec(), a_mk2.stamp.to_sec(), mk),
                       (a_kb2.stamp.to_sec(), a_kb3.stamp.to_sec(), kb)])
        self.assertEqual(len(spans), 3)
        for (s, e, lab), (ws, we, src) in zip(spans, want):
            self.assertAlmostEqual(s, ws, delta=1e-9)
            self.assertAlmostEqual(e, we, delta=1e-9)
            self.assertTrue(lab.endswith("from " + src), lab)
        t_first = min(s for s, _, _ in spans)
        first_on = next(r["t"] for r in rows if r["t"] >= t_first - 1.0 and
                        math.sqrt(sum(x * x for x in r["true"][:3])) > 1e-9)
        print("  first push shaded from %.3f s; wrench/true first carries it at %.3f s (requirement: within one "
              "period %.3f s after)" % (t_first, first_on, PERIOD))
        self.assertGreater(first_on, t_first)
        self.assertLessEqual(first_on - t_first, PERIOD + 1e-9)
        # plot_run itself on the bag.
        res = subprocess.run(["/usr/bin/python3", find_script("plot_run"), bag, "--out", os.path.join(out, "push_teleop_plots")],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=180)
        print(res.stdout)
        self.assertEqual(res.returncode, 0)
        self.assertIn("_wrench.png", res.stdout)


if __name__ == "__main__":
    rospy.init_node("push_teleop_test")
    rostest.rosrun("aerial_phri", "push_teleop", PushTeleopTest)
