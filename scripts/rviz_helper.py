#!/usr/bin/python3
"""What rviz cannot show directly, inside one vehicle namespace (launch/include/rviz_vehicle.launch):
reference/nominal and reference (MultiDOFJointTrajectory, one point in world) as PoseStamped on
viz/reference_nominal and viz/reference, and the path flown (odometry) and the nominal one as
nav_msgs/Path on viz/path and viz/path_nominal. Paths keep a pose every ~period s of sim time
(default 0.05) over the last ~length s (default 120); 'world' frame. Not a lockstep participant:
it never slows a run and may drop messages (it is only for watching). Non-finite poses are skipped."""
import math

import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path
from trajectory_msgs.msg import MultiDOFJointTrajectory


def finite_pose(p):
    v = (p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y,
         p.orientation.z, p.orientation.w)
    return all(math.isfinite(x) for x in v)


class Trail:
    def __init__(self, topic, period, length):
        self.pub = rospy.Publisher(topic, Path, queue_size=1, latch=True)
        self.path = Path()
        self.path.header.frame_id = "world"
        self.period, self.keep = period, max(2, int(length / period))
        self.last = None

    def add(self, pose_stamped):
        t = pose_stamped.header.stamp.to_sec()
        if self.last is not None and self.last <= t < self.last + self.period:
            return
        self.last = t  # also restarts after a backward jump (a new run on the same master)
        self.path.poses.append(pose_stamped)
        del self.path.poses[:-self.keep]
        self.path.header.stamp = pose_stamped.header.stamp
        self.pub.publish(self.path)


def to_pose(msg):
    """The pose of a one-point reference, or None."""
    if not msg.points or not msg.points[0].transforms:
        return None
    tf = msg.points[0].transforms[0]
    ps = PoseStamped()
    ps.header.stamp = msg.header.stamp
    ps.header.frame_id = "world"
    ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = (
        tf.translation.x, tf.translation.y, tf.translation.z)
    ps.pose.orientation = tf.rotation
    return ps if finite_pose(ps.pose) else None


def main():
    rospy.init_node("rviz_helper")
    period = float(rospy.get_param("~period", 0.05))
    length = float(rospy.get_param("~length", 120.0))
    if not (math.isfinite(period) and period > 0 and math.isfinite(length) and length > 0):
        rospy.logfatal("rviz_helper: `%s` and `%s` must be finite and > 0" %
                       (rospy.resolve_name("~period"), rospy.resolve_name("~length")))
        raise SystemExit(2)
    flown = Trail("viz/path", period, length)
    nominal_trail = Trail("viz/path_nominal", period, length)
    pub_nominal = rospy.Publisher("viz/reference_nominal", PoseStamped, queue_size=1)
    pub_shaped = rospy.Publisher("viz/reference", PoseStamped, queue_size=1)

    def on_odom(m):
        ps = PoseStamped(header=m.header, pose=m.pose.pose)
        ps.header.frame_id = "world"
        if finite_pose(ps.pose):
            flown.add(ps)

    def on_nominal(m):
        ps = to_pose(m)
        if ps:
            pub_nominal.publish(ps)
            nominal_trail.add(ps)

    def on_shaped(m):
        ps = to_pose(m)
        if ps:
            pub_shaped.publish(ps)

    rospy.Subscriber("odometry", Odometry, on_odom, queue_size=1)
    rospy.Subscriber("reference/nominal", MultiDOFJointTrajectory, on_nominal, queue_size=1)
    rospy.Subscriber("reference", MultiDOFJointTrajectory, on_shaped, queue_size=1)
    rospy.spin()


if __name__ == "__main__":
    main()
