// lockstep_recorder: records topics to a bag as a lockstep participant (see lockstep_recorder.h).
#include "lockstep_recorder.h"
#include "common/node_main.h"

int main(int argc, char** argv) { return aerial_phri::runNode<aerial_phri::LockstepRecorder>(argc, argv, "lockstep_recorder"); }
