#!/usr/bin/python3
"""rostest of the Crazyflie's force-mode rendering at its documented maximum stiffness
(haptic_quadrotor_hold.test; issue 16 item 8: "the Crazyflie spring at the documented maximum
stiffness stable for 30 s held; no false release while held"). The scripted hand grabs at 5 s,
pulls the handle 4.4 cm against the virtual spring from 6 to 8 s and holds still until after the
window. Requirements, each printed beside its measurement:
 - the tilt oscillation does not grow: its half-amplitude (max - min of the tilt about its window
   mean, halved) over ~late is below ~late_max and below 1.5 x that over ~early plus 5 mrad
   (the noise floor: attitude noise 2 mrad);
 - no "the hand let go" from the controller while the hand holds (/rosout), zero events;
 - no lockstep timeout."""
import os
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from std_msgs.msg import UInt64


def tilt(q):
    x, y, z, w = q
    bz = 1.0 - 2.0 * (x * x + y * y)  # R(2, 2)
    return math.acos(max(-1.0, min(1.0, bz)))


class Rec(object):
    def __init__(self, ns):
        self.lock = threading.Lock()
        self.tilt = {}
        self.let_go = []
        self.timeouts = 0
        self.ack = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, self.on_timeouts, queue_size=10)
        rospy.Subscriber(ns + "/odometry", Odometry, self.on_odom, queue_size=100000, buff_size=2 ** 24,
                         tcp_nodelay=True)

    def on_log(self, m):
        if "the hand let go" in m.msg:
            with self.lock:
                self.let_go.append(m.msg)

    def on_timeouts(self, m):
        self.timeouts = m.data

    def on_odom(self, m):
        q = m.pose.pose.orientation
        with self.lock:
            self.tilt[m.header.stamp.to_nsec()] = tilt((q.x, q.y, q.z, q.w))
        a = PointStamped()
        a.header.stamp = m.header.stamp
        try:
            self.ack.publish(a)
        except rospy.ROSException:
            pass

    def now(self):
        with self.lock:
            return max(self.tilt) * 1e-9 if self.tilt else 0.0


class HapticHold(unittest.TestCase):
    def test_hold(self):
        ns = "/" + rospy.get_param("~ns").strip("/")
        hold = [float(x) for x in rospy.get_param("~hold")]
        early = [float(x) for x in rospy.get_param("~early")]
        late = [float(x) for x in rospy.get_param("~late")]
        late_max = float(rospy.get_param("~late_max"))
        rec = Rec(ns)
        deadline = time.time() + 480.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1"))
        while rec.now() < hold[1] + 0.2 and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        time.sleep(1.0)  # the last /rosout lines
        with rec.lock:
            tl, let_go = dict(rec.tilt), list(rec.let_go)
        self.assertGreaterEqual(max(tl) * 1e-9, hold[1], "the run did not reach %.1f s" % hold[1])

        def amp(w):
            v = [tl[k] for k in sorted(tl) if w[0] <= k * 1e-9 <= w[1]]
            mean = sum(v) / len(v)
            return 0.5 * (max(v) - min(v)), mean

        (a_e, m_e), (a_l, m_l) = amp(early), amp(late)
        print("\n=== haptic quad_hold: tilt over [%.0f, %.0f] s: mean %.4f rad, half-amplitude %.4f rad; over [%.0f, "
              "%.0f] s: mean %.4f rad, half-amplitude %.4f rad (requirement: < %.3f rad and < 1.5 x early + 0.005 = "
              "%.4f: not growing; the issue's unstable run grew 0.027 -> 0.104 rad in 3 s)" %
              (early[0], early[1], m_e, a_e, late[0], late[1], m_l, a_l, late_max, 1.5 * a_e + 0.005))
        self.assertLess(a_l, late_max)
        self.assertLess(a_l, 1.5 * a_e + 0.005)
        print("'the hand let go' events while the hand holds: %d (requirement 0)%s" %
              (len(let_go), (": " + let_go[0]) if let_go else ""))
        self.assertEqual(len(let_go), 0)
        print("lockstep timeouts: %d (requirement 0)" % rec.timeouts)
        self.assertEqual(rec.timeouts, 0)


if __name__ == "__main__":
    rospy.init_node("haptic_hold_test")
    rostest.rosrun("aerial_phri", "haptic_hold_test", HapticHold)
