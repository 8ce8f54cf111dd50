# A push as the simulator applies it (multirotor_sim publishes it on <ns>/push/applied, not
# latched): one message when it accepts a Push (aerial_phri/Push on <ns>/push), and one when a push
# stops acting early: the vehicle left its contact stroke, or the publisher of a held push is gone.
# A rejected Push gives none.
#
# stamp   : sim time from which it acts: the Push's header.stamp, or the sim time it arrived at
#           when that stamp is zero ("now", as `rostopic pub` sends it) or already past.
# end     : sim time at which its duration ends; zero: held until its source's next push.
# source  : the publisher node that pushed. Pushes of different sources add; a source's new push
#           replaces only that source's push.
# event   : "accepted": acts from stamp (a zero wrench: the source releases at stamp);
#           "beyond_stroke": the source's push stopped acting at stamp (force, torque zero);
#           "publisher_left": the source's publisher is gone, its held pushes end at stamp
#           (force, torque zero; its pushes with a duration run out as scheduled).
# frame_id, force (N), torque (N m), point (m, body frame): as in the Push.
# No std_msgs/Header on purpose: the lockstep recorder writes a header-stamped topic once per
# stamp (a republished state), and two hands applied at the same sim time are two events.
time stamp
time end
string source
string event
string frame_id
geometry_msgs/Vector3 force
geometry_msgs/Vector3 torque
geometry_msgs/Point point
