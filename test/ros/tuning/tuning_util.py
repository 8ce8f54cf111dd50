"""Shared by the live-tuning rostests (docs/live_tuning.md): a lockstep participant that records
the loop and makes scheduled dynamic_reconfigure requests while the simulator waits for it.

It answers each state on `<ns>/recorder/ack` (flight.launch recorder:=true declares that slot),
so the simulator publishes state t_{k+1} only after this node answered t_k. A change scheduled
for sim time T is sent (and its reply awaited) while answering the last state before T, with
apply_at = T: every participant then applies it at its answer to the first state stamped >= T, in
every run (the rule of include/aerial_phri/common/live_tuning.h)."""
import struct
import threading

import rospy
from dynamic_reconfigure.msg import BoolParameter, Config, DoubleParameter
from dynamic_reconfigure.srv import Reconfigure
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from trajectory_msgs.msg import MultiDOFJointTrajectory

PERIOD = 0.002  # s, the flight's control period (config/sim.yaml)


def config_msg(changes, apply_at=0.0):
    c = Config()
    for name, v in changes.items():
        if isinstance(v, bool):
            c.bools.append(BoolParameter(name=name, value=v))
        else:
            c.doubles.append(DoubleParameter(name=name, value=float(v)))
    if apply_at:
        c.doubles.append(DoubleParameter(name="apply_at", value=float(apply_at)))
    return c


def reply_values(resp):
    """{name: value} of a Reconfigure reply (the server's reported config)."""
    return {p.name: p.value for p in resp.config.doubles + resp.config.bools}


def stamp_of_raw(buff):
    """header.stamp (ns) of a serialized message that starts with a std_msgs/Header."""
    _seq, secs, nsecs = struct.unpack_from("<III", buff, 0)
    return secs * 1000000000 + nsecs


class LockstepTuner(object):
    def __init__(self, ns, raw_topics=(), stop_at=None):
        self.ns = ns
        self.lock = threading.Lock()
        self.stop_at = stop_at  # s: no more recording nor answers from this state on
        self.schedule = []  # [(T, service, changes)], sorted
        self.replies = []  # [(T, service, changes, reply dict)]
        self.pos, self.nom, self.ref = {}, {}, {}
        self.raw = {t: [] for t in raw_topics}  # topic -> [(stamp ns, bytes)] in arrival order
        self.last_stamp = -1.0
        big = dict(queue_size=None, buff_size=2 ** 24, tcp_nodelay=True)
        self.ack_pub = rospy.Publisher(ns + "/recorder/ack", PointStamped, queue_size=100, tcp_nodelay=True)
        # One subscription per topic (rospy shares one per topic and process, with the first
        # subscriber's type): raw bytes, deserialized here where the content is needed.
        typed = {"reference/nominal": (MultiDOFJointTrajectory, lambda m: self.on_ref(self.nom, m)),
                 "reference": (MultiDOFJointTrajectory, lambda m: self.on_ref(self.ref, m)),
                 "odometry": (Odometry, self.on_odom)}
        self.subs = []
        for t in set(raw_topics) | set(typed):
            cls, cb = typed.get(t, (None, None))
            self.subs.append(rospy.Subscriber(ns + "/" + t, rospy.AnyMsg,
                                              lambda m, t=t, cls=cls, cb=cb: self.on_any(t, m, cls, cb), **big))

    def close(self):
        """Stops recording and answering (before another run starts on the same master)."""
        self.stop_at = -1.0
        for s in self.subs:
            s.unregister()
        self.ack_pub.unregister()

    def at(self, t, node, changes):
        """Schedule a request to <ns>/<node>/set_parameters applying from sim time t (s)."""
        self.schedule.append((t, self.ns + "/" + node + "/set_parameters", changes))
        self.schedule.sort(key=lambda x: x[0])

    def stopped(self, t):
        return self.stop_at is not None and t >= self.stop_at - 1e-9

    def on_any(self, topic, m, cls, cb):
        if topic in self.raw:
            s = stamp_of_raw(m._buff)
            if not self.stopped(s * 1e-9):
                with self.lock:
                    self.raw[topic].append((s, bytes(m._buff)))
        if cls is not None:
            cb(cls().deserialize(m._buff))

    def on_ref(self, store, m):
        t = m.header.stamp.to_sec()
        if m.points and m.points[0].transforms and not self.stopped(t):
            p = m.points[0].transforms[0].translation
            store[m.header.stamp.to_nsec()] = (p.x, p.y, p.z)

    def on_odom(self, m):
        t = m.header.stamp.to_sec()
        if self.stopped(t):
            return  # no answer: the simulator drops this optional participant and runs on
        p = m.pose.pose.position
        self.pos[m.header.stamp.to_nsec()] = (p.x, p.y, p.z)
        self.last_stamp = t
        # Requests due before the next state: sent now, while the simulator waits for this answer.
        while self.schedule and t + PERIOD >= self.schedule[0][0] - 1e-9:
            T, service, changes = self.schedule.pop(0)
            rospy.wait_for_service(service, 10.0)
            resp = rospy.ServiceProxy(service, Reconfigure)(config_msg(changes, T))
            self.replies.append((T, service, changes, reply_values(resp)))
        ack = PointStamped()
        ack.header.stamp = m.header.stamp
        self.ack_pub.publish(ack)

    def offset_x(self, t0, t1):
        """Mean shaped offset (reference - nominal, x, m) and vehicle offset (odometry - nominal)
        over the states stamped in [t0, t1] s."""
        ks = [k for k in sorted(self.pos) if t0 <= k * 1e-9 <= t1 and k in self.nom and k in self.ref]
        if not ks:
            return float("nan"), float("nan")
        shaped = sum(self.ref[k][0] - self.nom[k][0] for k in ks) / len(ks)
        vehicle = sum(self.pos[k][0] - self.nom[k][0] for k in ks) / len(ks)
        return shaped, vehicle
