// multirotor_controller: any law, one allocator, lockstep (see multirotor_controller.h).
#include "multirotor_controller.h"
#include "common/node_main.h"

int main(int argc, char** argv) { return aerial_phri::runNode<aerial_phri::MultirotorController>(argc, argv, "multirotor_controller"); }
