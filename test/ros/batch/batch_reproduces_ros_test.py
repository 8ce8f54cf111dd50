#!/usr/bin/python3
"""The batch runner reproduces the lockstep ROS run (see batch_reproduces_ros.test and
batch_reproduces_ros_haptic.test).

Parameters: ~ns, ~duration (s sim), ~pkg_dir, ~pushes (optional: sent to the simulator before the
first answer, as push_script.py would), ~batch_args (optional: the aerial_phri_batch options that
give the launch file's scenario, whitespace-separated; empty: its defaults, push_interaction's),
~expect (optional: {max_p_x_above: m, final_p_z_below: m}: the ROS run must show the scenario's
events, e.g. the hand pushing the vehicle into the wall and the land, or the comparison proves
little).

Requirement (issue 11): the odometry of aerial_phri_batch and of the ROS run of the same scenario
and seed agree within 1e-9 m at every stamp t_0 ... t_N. The test also prints the largest
attitude, velocity and estimate differences, and where the position difference first exceeds
1e-9 m if it does."""
import csv
import math
import os
import subprocess
import sys
import time
import unittest

import roslib.packages
import rospy
import rostest
from aerial_phri.msg import Push
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt64

PKG = "aerial_phri"
REQUIREMENT_M = 1e-9


def batch_binary():
    found = roslib.packages.find_node(PKG, "aerial_phri_batch")
    return found[0] if found else "aerial_phri_batch"


class BatchReproducesRos(unittest.TestCase):
    def test_odometry_matches(self):
        ns = "/" + rospy.get_param("~ns", "hex").strip("/")
        duration = float(rospy.get_param("~duration"))
        pkg_dir = rospy.get_param("~pkg_dir")
        ros_odom, ros_est, timeouts = {}, {}, [0]
        n = int(round(duration / 0.002))
        ack = []  # advertised last: the simulator starts once it sees this publisher

        def on_odom(m):
            if m.header.stamp.to_nsec() > n * 2000000:
                return  # recorded all: no answer, the simulator stops at the next state
            p, q, v = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist.linear
            ros_odom[m.header.stamp.to_nsec()] = (p.x, p.y, p.z, q.w, q.x, q.y, q.z, v.x, v.y, v.z)
            a = PointStamped()
            a.header.stamp = m.header.stamp
            ack[0].publish(a)  # the recorder participant's answer: written, the simulator may go on

        def on_est(m):
            f = m.wrench.force
            ros_est[m.header.stamp.to_nsec()] = (f.x, f.y, f.z)

        # The pushes first (as push_script.py sends them: stamped with their sim time), then the
        # subscriptions that answer the states: the simulator cannot pass t_0 before they are in.
        push = rospy.Publisher(ns + "/push", Push, queue_size=100)
        wall0 = time.time()
        while push.get_num_connections() == 0 and time.time() - wall0 < 60.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.01)
        self.assertGreater(push.get_num_connections(), 0, "the simulator does not subscribe to push")
        pushes = sorted(rospy.get_param("~pushes", []), key=lambda e: float(e["t"]))
        for e in pushes:
            m = Push()
            m.header.stamp = rospy.Time.from_sec(float(e["t"]))
            m.header.frame_id = str(e.get("frame", "world"))
            m.force.x, m.force.y, m.force.z = [float(x) for x in e.get("force", [0, 0, 0])]
            m.torque.x, m.torque.y, m.torque.z = [float(x) for x in e.get("torque", [0, 0, 0])]
            m.point.x, m.point.y, m.point.z = [float(x) for x in e.get("point", [0, 0, 0])]
            m.duration = float(e.get("duration", 0.0))
            push.publish(m)
        if pushes:
            time.sleep(0.5)  # delivered before the first answer
        big = dict(queue_size=None, buff_size=2 ** 24, tcp_nodelay=True)
        rospy.Subscriber(ns + "/wrench/estimate", WrenchStamped, on_est, **big)
        rospy.Subscriber(ns + "/odometry", Odometry, on_odom, **big)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, lambda m: timeouts.__setitem__(0, m.data))
        ack.append(rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True))
        wall0 = time.time()
        while len(ros_odom) < n + 1 and not rospy.is_shutdown() and time.time() - wall0 < 200.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")):
            time.sleep(0.05)
        ros_wall = time.time() - wall0
        ros_odom = dict(ros_odom)

        trace = os.path.join(os.environ.get("ROS_HOME", "/tmp"), "aerial_phri_%s.csv" % rospy.get_name().strip("/"))
        batch_args = str(rospy.get_param("~batch_args", "")).split()
        cmd = [batch_binary(), "run", "--pkg", pkg_dir, "--duration", repr(duration)] + batch_args + ["--trace", trace]
        wall1 = time.time()
        out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        batch_wall = time.time() - wall1
        print(out.stdout)
        self.assertEqual(out.returncode, 0, " ".join(cmd))
        batch = {}
        with open(trace) as f:
            rows = csv.DictReader(line for line in f if not line.startswith("#"))
            for r in rows:
                batch[int(r["t_ns"])] = r

        common = sorted(set(ros_odom) & set(batch))
        dp = dq = dv = df = 0.0
        first_bad = None
        for t in common:
            a, b = ros_odom[t], batch[t]
            e = math.sqrt(sum((a[i] - float(b[k])) ** 2 for i, k in enumerate(("p_x", "p_y", "p_z"))))
            dq = max(dq, max(abs(a[3 + i] - float(b[k])) for i, k in enumerate(("q_w", "q_x", "q_y", "q_z"))))
            dv = max(dv, max(abs(a[7 + i] - float(b[k])) for i, k in enumerate(("v_x", "v_y", "v_z"))))
            if t in ros_est:
                df = max(df, max(abs(ros_est[t][i] - float(b[k])) for i, k in enumerate(("est_f_x", "est_f_y", "est_f_z"))))
            if e > REQUIREMENT_M and first_bad is None:
                first_bad = (t, e)
            dp = max(dp, e)
        print("[batch_reproduces_ros] ROS run: %d states in %.1f s wall with this recorder (%d lockstep timeouts); batch: %d states "
              "in %.2f s wall; %d stamps compared" % (len(ros_odom), ros_wall, timeouts[0], len(batch), batch_wall,
                                                     len(common)))
        print("[batch_reproduces_ros] max |p_batch - p_ros| = %.3g m (requirement <= %g m); max quaternion "
              "component %.3g, velocity %.3g m/s, estimate %.3g N" % (dp, REQUIREMENT_M, dq, dv, df))
        if first_bad:
            print("[batch_reproduces_ros] first stamp beyond the requirement: t = %.3f s (%.3g m)"
                  % (1e-9 * first_bad[0], first_bad[1]))
        # The comparison can fail: the batch run with another noise seed must differ from the ROS run.
        other = trace + ".seed2.csv"
        subprocess.run(cmd[:-1] + [other, "--seed", "2"], stdout=subprocess.DEVNULL, check=True)
        with open(other) as f:
            rows = csv.DictReader(line for line in f if not line.startswith("#"))
            dp_other = max(math.sqrt(sum((ros_odom[int(r["t_ns"])][i] - float(r[k])) ** 2
                                         for i, k in enumerate(("p_x", "p_y", "p_z"))))
                           for r in rows if int(r["t_ns"]) in ros_odom)
        print("[batch_reproduces_ros] the same batch run with noise seed 2: max difference %.3g m" % dp_other)
        self.assertGreater(dp_other, 1e3 * REQUIREMENT_M, "the comparison does not see a different seed")
        self.assertGreaterEqual(len(common), n, "stamps missing: ROS %d, batch %d" % (len(ros_odom), len(batch)))
        self.assertEqual(set(ros_odom), set(batch) & set(ros_odom), "stamps of the ROS run missing in the batch run")
        expect = rospy.get_param("~expect", {})
        last = ros_odom[max(ros_odom)]
        max_x = max(v[0] for v in ros_odom.values())
        print("[batch_reproduces_ros] the ROS run: max p_x %.4f m, final p_z %.4f m (expected: %s)" % (max_x, last[2], expect))
        if "max_p_x_above" in expect:
            self.assertGreater(max_x, float(expect["max_p_x_above"]), "the scenario's push along x did not happen")
        if "final_p_z_below" in expect:
            self.assertLess(last[2], float(expect["final_p_z_below"]), "the scenario's land did not happen")
        self.assertLessEqual(dp, REQUIREMENT_M)


if __name__ == "__main__":
    rospy.init_node("batch_reproduces_ros_test")
    rostest.rosrun(PKG, "batch_reproduces_ros", BatchReproducesRos, sys.argv)
