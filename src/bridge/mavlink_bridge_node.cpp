// mavlink_bridge: the vehicle side of the topic contract over MAVLink 2 (see mavlink_bridge.h).
#include "mavlink_bridge.h"
#include "common/node_main.h"

int main(int argc, char** argv) { return aerial_phri::runNode<aerial_phri::MavlinkBridge>(argc, argv, "mavlink_bridge"); }
