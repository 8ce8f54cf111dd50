"""Shared by the estimation rostests: a Python lockstep participant that records what the
estimation tests score (the simulator waits for its answer on <ns>/recorder/ack every state (flight.launch recorder:=true), so no
state is lost and pushes stamped at fixed sim times meet a script that already listens)."""
import threading

import rospy
from geometry_msgs.msg import PointStamped, WrenchStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt64

AXES = ("fx", "fy", "fz", "tx", "ty", "tz")


def vec6(m):
    f, t = m.wrench.force, m.wrench.torque
    return (f.x, f.y, f.z, t.x, t.y, t.z)


class LockstepRecorder(object):
    """Records odometry positions and WrenchStamped topics of one vehicle by stamp (ns) and answers
    each odometry on test/answer. snapshot() returns copies that are safe to iterate."""

    def __init__(self, ns, wrench_topics):
        self.ns = ns
        self.lock = threading.Lock()
        self.position = {}  # stamp_ns -> (x, y, z) world
        self.wrench = {t: {} for t in wrench_topics}
        self.timeouts = 0
        self.timeouts_scored = 0
        # Timeouts before the run is under way (sim t < 1 s) are the start-up's: the simulator
        # starts its lockstep before a slow Python test (a loaded machine: > 5 s) has subscribed,
        # times out once and republishes t_0. Only later ones are scored.
        self.timeouts_at_start = None
        self.answer = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100,
                                      tcp_nodelay=True)
        for t in wrench_topics:
            rospy.Subscriber(ns + "/" + t, WrenchStamped, self._on_wrench, callback_args=t,
                             queue_size=100000, buff_size=2 ** 24, tcp_nodelay=True)
        rospy.Subscriber("/sim/lockstep_timeouts", UInt64, self._on_timeouts, queue_size=10)
        rospy.Subscriber(ns + "/odometry", Odometry, self._on_odom, queue_size=100000,
                         buff_size=2 ** 24, tcp_nodelay=True)

    def _on_wrench(self, m, topic):
        with self.lock:
            self.wrench[topic][m.header.stamp.to_nsec()] = vec6(m)

    def _on_timeouts(self, m):
        self.timeouts = m.data

    def _on_odom(self, m):
        p = m.pose.pose.position
        with self.lock:
            self.position[m.header.stamp.to_nsec()] = (p.x, p.y, p.z)
            if self.timeouts_at_start is None and m.header.stamp.to_sec() >= 1.0:
                self.timeouts_at_start = self.timeouts
        a = PointStamped()
        a.header.stamp = m.header.stamp
        self.answer.publish(a)

    def now(self):
        with self.lock:
            return max(self.position) * 1e-9 if self.position else 0.0

    def snapshot(self):
        """Copies of the records and the lockstep timeout count now (later ones, e.g. while the
        script scores and answers late, do not concern the scored run)."""
        with self.lock:
            self.timeouts_scored = self.timeouts - (self.timeouts_at_start or 0)
            return dict(self.position), {t: dict(d) for t, d in self.wrench.items()}
