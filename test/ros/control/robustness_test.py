#!/usr/bin/python3
"""rostest, issue 4 robustness side by side (robustness.test): both hexarotors, controller models
20 % light, hover settled; a 2 N world +y force from t = 10 s for 10 s, then released.
Super-twisting: peak deviation < 3 cm, back within 1 cm within 3 s of onset and of release; it
beats feedback linearization (shipped gains) on peak deviation and on the integral of position
error over the window [10 s, 30 s]. Errors are |p(t_k) - p_ref(t_k)| with the reference stamped
t_k. Every figure is printed."""
import os
import math
import sys
import time
import unittest

import rospy
import rostest
from aerial_phri.msg import Push
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt64
from trajectory_msgs.msg import MultiDOFJointTrajectory

ONSET, HOLD, END = 10.0, 10.0, 30.0
FORCE_Y = 2.0  # N, world


class Track(object):
    def __init__(self, ns):
        self.odom, self.ref = {}, {}
        rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, queue_size=100000,
                         buff_size=2 ** 24, tcp_nodelay=True)
        rospy.Subscriber(ns + "/reference/nominal", MultiDOFJointTrajectory, self.on_ref,
                         queue_size=100000, buff_size=2 ** 24, tcp_nodelay=True)
        self.push = rospy.Publisher(ns + "/push", Push, queue_size=10, latch=True)
        # An optional lockstep participant (robustness.test): the simulator waits for this answer
        # to each state, so no odometry is lost however loaded the machine (before: 8566 of 9500
        # needed were received at a load of 20). Advertised last: the simulator starts once it
        # sees this publisher, and by then the subscriptions above are in place.
        self.ack = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True)

    def on_odom(self, m):
        p = m.pose.pose.position
        self.odom[m.header.stamp.to_nsec()] = (m.header.stamp.to_sec(), (p.x, p.y, p.z))
        a = PointStamped()
        a.header.stamp = m.header.stamp
        self.ack.publish(a)

    def on_ref(self, m):
        if m.points and m.points[0].transforms:
            t = m.points[0].transforms[0].translation
            self.ref[m.header.stamp.to_nsec()] = (t.x, t.y, t.z)

    def errors(self):
        """Sorted (t, |p - p_ref|) over the stamps that have both."""
        return [(self.odom[k][0], math.dist(self.odom[k][1], self.ref[k]))
                for k in sorted(self.odom) if k in self.ref]


def score(errors):
    dt = 0.002
    onset = [e for t, e in errors if ONSET - 0.5 <= t < ONSET]
    window = [(t, e) for t, e in errors if ONSET <= t <= END]
    last_out_on = max([t for t, e in window if t < ONSET + HOLD and e >= 0.01], default=ONSET)
    last_out_off = max([t for t, e in window if t >= ONSET + HOLD and e >= 0.01], default=ONSET + HOLD)
    return dict(before=max(onset) if onset else float("nan"),
                peak=max(e for _, e in window), iae=sum(e for _, e in window) * dt,
                back_onset=last_out_on - ONSET, back_release=last_out_off - ONSET - HOLD,
                samples=len(window))


class RobustnessTest(unittest.TestCase):
    def test_super_twisting_beats_feedback_linearization(self):
        fl, sta = Track("/fl"), Track("/sta")
        timeouts = [0]
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, lambda m: timeouts.__setitem__(0, m.data))
        # A push is applied from its header stamp (docs/conventions.md): send it now, stamped t = 10 s.
        deadline = time.time() + 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while (fl.push.get_num_connections() == 0 or sta.push.get_num_connections() == 0) and \
                time.time() < deadline:
            time.sleep(0.01)
        for track in (fl, sta):
            m = Push()
            m.header.stamp = rospy.Time.from_sec(ONSET)
            m.header.frame_id = "world"
            m.force.y = FORCE_Y
            m.duration = HOLD
            track.push.publish(m)
        while rospy.Time.now().to_sec() < END + 0.1 and time.time() < deadline + 120.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.01)
        time.sleep(0.5)  # the last messages
        r_fl, r_sta = score(fl.errors()), score(sta.errors())
        for name, r in (("feedback_linearization", r_fl), ("super_twisting", r_sta)):
            print("%-22s model 20%% light, 2 N +y from 10 s for 10 s: error before %.1f mm, peak %.1f mm, "
                  "IAE %.4f m s, back within 1 cm %.2f s after onset, %.2f s after release (%d states)"
                  % (name, 1000 * r["before"], 1000 * r["peak"], r["iae"], r["back_onset"],
                     r["back_release"], r["samples"]))
        sys.stdout.flush()
        self.assertEqual(timeouts[0], 0, "lockstep timeouts fired")
        for r in (r_fl, r_sta):
            self.assertGreater(r["samples"], 0.999 * (END - ONSET) * 500)  # every state answered: 10001
            self.assertLess(r["before"], 0.01)  # the mismatch had settled
        self.assertLess(r_sta["peak"], 0.03)
        self.assertLessEqual(r_sta["back_onset"], 3.0)
        self.assertLessEqual(r_sta["back_release"], 3.0)
        self.assertLess(r_sta["peak"], r_fl["peak"])
        self.assertLess(r_sta["iae"], r_fl["iae"])


if __name__ == "__main__":
    rospy.init_node("robustness_test")
    rostest.rosrun("aerial_phri", "robustness", RobustnessTest, sys.argv)
