// wrench_observer: external wrench estimate, lockstep participant (see wrench_observer.h).
#include "wrench_observer.h"
#include "common/node_main.h"

int main(int argc, char** argv) { return aerial_phri::runNode<aerial_phri::WrenchObserverNode>(argc, argv, "wrench_observer"); }
