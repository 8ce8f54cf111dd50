#!/usr/bin/python3
"""A hand in its own process, for sim_push_left_test: publishes one Push (latched) on TOPIC and
stays until it is stopped (SIGTERM: rospy unregisters from the master) or killed (SIGKILL: it does
not).  Usage: sim_pusher.py TOPIC START_S FORCE_X_N DURATION_S __name:=NODE"""
import sys

import rospy
from aerial_phri.msg import Push

if __name__ == '__main__':
    argv = rospy.myargv(sys.argv)
    topic, start, fx, duration = argv[1], float(argv[2]), float(argv[3]), float(argv[4])
    rospy.init_node('sim_pusher')
    pub = rospy.Publisher(topic, Push, queue_size=1, latch=True)
    p = Push()
    p.header.stamp = rospy.Time.from_sec(start)
    p.header.frame_id = 'world'
    p.force.x = fx
    p.duration = duration
    pub.publish(p)  # latched: the simulator gets it whenever it connects
    rospy.spin()
