// virtual_environment: odometry (the handle pose) -> haptic/wrench_desired (see virtual_environment_server.h).
#include "virtual_environment_server.h"
#include "common/node_main.h"

int main(int argc, char** argv) { return aerial_phri::runNode<aerial_phri::VirtualEnvironmentServer>(argc, argv, "virtual_environment"); }
