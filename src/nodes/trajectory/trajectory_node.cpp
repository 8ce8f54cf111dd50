// trajectory: plays a timeline into reference/nominal (see trajectory_player.h).
#include "trajectory_player.h"
#include "common/node_main.h"

int main(int argc, char** argv) { return aerial_phri::runNode<aerial_phri::TrajectoryPlayer>(argc, argv, "trajectory"); }
