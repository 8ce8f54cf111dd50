#!/usr/bin/python3
"""No ROS: the plots shade a push when it acted (aerial_phri_plots.applied_spans, from the
simulator's push/applied and the run info), and push_teleop's push logic (PushState: steps,
limits, frame toggle). The rostest push_teleop.test checks the same shading on a recorded bag.

- a push stamped zero is shaded from the sim time the simulator applied it (its push/applied
  stamp), not from t = 0;
- pushes of two sources overlap (they add); a source's new push ends only its own span; a push
  stopped beyond the contact stroke ends there; a duration ends it;
- a scripted push of the run info without an applied message (sent before the recorder listened)
  is still shaded, at its stamp; one with an applied message is shaded once."""
import importlib.machinery
import importlib.util
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import aerial_phri_plots as plots  # noqa: E402


def load_teleop():
    loader = importlib.machinery.SourceFileLoader("push_teleop", os.path.join(SCRIPTS, "push_teleop"))
    spec = importlib.util.spec_from_loader("push_teleop", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def applied(t, source, force=(0, 0, 0), torque=(0, 0, 0), end=0.0, event="accepted", frame="world"):
    return dict(t=t, end=end, source=source, event=event, frame=frame, force=force, torque=torque)


class AppliedSpansTest(unittest.TestCase):
    def test_stamp_zero_push_at_its_arrival(self):
        # Sent stamped 0 ("now"); the simulator applied it at 12.302 s and released it at 17.5 s.
        spans = plots.applied_spans([applied(12.302, "/rostopic_1", force=(1.5, 0, 0)),
                                     applied(17.5, "/rostopic_1")], [], t_last=20.0)
        self.assertEqual(len(spans), 1)
        self.assertEqual(spans[0][:2], (12.302, 17.5))
        self.assertIn("F [1.5, 0, 0] N (world) from /rostopic_1", spans[0][2])

    def test_sources_add_and_replace_only_their_own(self):
        a = [applied(1.0, "/hex/push_keyboard", force=(1, 0, 0)),
             applied(2.0, "/hex/push_marker", force=(0, 1, 0)),
             applied(3.0, "/hex/push_keyboard", force=(2, 0, 0)),     # replaces the keyboard's own
             applied(4.0, "/hex/push_marker", event="beyond_stroke"),  # the stroke stopped it
             applied(5.0, "/hex/push_keyboard", force=(0, 0, 1), end=5.5),
             applied(6.0, "/hex/push_keyboard", force=(0, 0, 1)), applied(6.0, "/hex/push_keyboard")]  # replaced at once
        spans = plots.applied_spans(a, [], t_last=10.0)
        got = [(s, e, lab.split(" from ")[1]) for s, e, lab in spans]
        self.assertEqual(got, [(1.0, 3.0, "/hex/push_keyboard"), (2.0, 4.0, "/hex/push_marker"),
                               (3.0, 5.0, "/hex/push_keyboard"), (5.0, 5.5, "/hex/push_keyboard")])

    def test_held_to_the_end_of_the_run(self):
        spans = plots.applied_spans([applied(1.0, "/a", torque=(0, 0, 0.2))], [], t_last=8.0)
        self.assertEqual(spans[0][:2], (1.0, 8.0))
        self.assertIn("tau [0, 0, 0.2] N m", spans[0][2])

    def test_run_info_pushes_the_recorder_missed(self):
        scripted = [dict(t=2.0, force=[1.5, 0, 0], duration=3.0), dict(t=8.0, force=[0, 1.5, 0], duration=2.0)]
        # The recorder heard neither scripted push; a person pushed later (stamp 0, applied at 6.1 s).
        spans = plots.applied_spans([applied(6.1, "/rostopic_9", force=(0, 0, 2)), applied(7.0, "/rostopic_9")],
                                    scripted, t_last=12.0)
        self.assertEqual([s[:2] for s in spans], [(2.0, 5.0), (6.1, 7.0), (8.0, 10.0)])
        self.assertIn("from the script (run info)", spans[0][2])
        # It heard the second one only: the first is shaded from the run info, as the script's source.
        spans = plots.applied_spans([applied(8.0, "/hex/push_script", force=(0, 1.5, 0), end=10.0)], scripted,
                                    t_last=12.0)
        self.assertEqual([(s, e, lab.split(" from ")[1]) for s, e, lab in spans],
                         [(2.0, 5.0, "/hex/push_script"), (8.0, 10.0, "/hex/push_script")])

    def test_vehicle_run_prefers_applied(self):
        run = plots.VehicleRun("/hex")
        run.odom.add(0, ((0, 0, 0), (0, 0, 0, 1), (0, 0, 0), (0, 0, 0)))
        run.odom.add(20 * 10 ** 9, ((0, 0, 0), (0, 0, 0, 1), (0, 0, 0), (0, 0, 0)))
        run.finish()
        run.push_msgs = [(0.0, 0.0, (1.0, 0, 0), (0, 0, 0), "world")]  # as sent: stamped zero
        self.assertEqual(run.push_spans()[0][0], 0.0)  # without push/applied: all an old bag can say
        run.applied = [applied(12.302, "/rostopic_1", force=(1.0, 0, 0))]
        self.assertEqual(run.push_spans()[0][:2], (12.302, 20.0))


class PushStateTest(unittest.TestCase):
    def setUp(self):
        self.tp = load_teleop()

    def test_steps_and_limits(self):
        s = self.tp.PushState(max_force=3.0, max_torque=0.5, force_step=1.0, torque_step=0.2)
        s.nudge("force", 0, 1)
        s.nudge("force", 1, -1)
        self.assertEqual(s.force, [1.0, -1.0, 0.0])
        for _ in range(5):
            s.nudge("force", 0, 1)
        self.assertLessEqual(math.sqrt(sum(x * x for x in s.force)), 3.0)  # the simulator refuses > 3 N whole
        self.assertIn("at the limit 3 N", s.note)
        s.scale_steps(0.5)
        self.assertEqual((s.force_step, s.torque_step), (0.5, 0.1))
        s.nudge("torque", 2, -1)
        self.assertEqual(s.torque, [0.0, 0.0, -0.1])
        s.release()
        self.assertTrue(s.is_zero())

    def test_marker_force_bounded_in_direction(self):
        s = self.tp.PushState(max_force=2.0, max_torque=None, force_step=1.0, torque_step=0.1)
        s.set([3.0, 4.0, 0.0], [0.0, 0.0, 9.0])
        self.assertAlmostEqual(s.force[0] / s.force[1], 0.75)
        self.assertAlmostEqual(math.sqrt(s.force[0] ** 2 + s.force[1] ** 2), 2.0 * self.tp.LIMIT_MARGIN)
        self.assertEqual(s.torque, [0.0, 0.0, 9.0])  # no torque limit known: the simulator checks

    def test_toggle_frame_keeps_the_push(self):
        s = self.tp.PushState(None, None, 1.0, 0.1)
        s.nudge("force", 0, 1)  # 1 N along world x
        yaw90 = (0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4))  # body x = world y
        s.toggle_frame(yaw90)
        self.assertEqual(s.frame, "body")
        self.assertAlmostEqual(s.force[0], 0.0)
        self.assertAlmostEqual(s.force[1], -1.0)  # world x is body -y
        s.toggle_frame(yaw90)
        self.assertAlmostEqual(s.force[0], 1.0)
        s.toggle_frame(None)  # no attitude: released, said so
        self.assertTrue(s.is_zero())
        self.assertIn("released", s.note)

    def test_keys_and_rotation_vector(self):
        self.assertEqual(self.tp.split_keys("w\x1b[Aa "), ["w", "\x1b[A", "a", " "])
        q0 = (0.0, 0.0, 0.0, 1.0)
        q = (math.sin(0.05), 0.0, 0.0, math.cos(0.05))  # 0.1 rad about x
        r = self.tp.rotation_vector(q0, q)
        self.assertAlmostEqual(r[0], 0.1)
        self.assertAlmostEqual(self.tp.urdf_mass('<robot name="r"><link name="a"><inertial><mass value="2.5"/>'
                                                 '</inertial></link><link name="b"/></robot>'), 2.5)


if __name__ == "__main__":
    unittest.main(verbosity=2)
