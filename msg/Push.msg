# An external wrench applied to a vehicle by a person or a test (simulator input).
#
# header.stamp   : sim time from which the push acts; zero = now.
# header.frame_id: frame of force and torque: "world" or "<ns>/base_link" / "base_link"
#                  (body, FLU). Empty = world.
# force          : N, in header.frame_id.
# torque         : N m, in header.frame_id (a pure couple, in addition to point x force).
# point          : m, application point in the body frame (base_link, from the CoM).
# duration       : s. > 0: acts that long; == 0: held until the next Push of the same publisher
#                  replaces it, or until that publisher is gone (exited, stopped, killed): a hand
#                  that left lets go. A zero wrench releases. Negative is rejected.
Header header
geometry_msgs/Vector3 force
geometry_msgs/Vector3 torque
geometry_msgs/Point point
float64 duration
