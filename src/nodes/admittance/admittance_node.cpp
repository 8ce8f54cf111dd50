// admittance: reference/nominal + wrench/estimate -> reference (see admittance_shaper.h).
#include "admittance_shaper.h"
#include "common/node_main.h"

int main(int argc, char** argv) { return aerial_phri::runNode<aerial_phri::AdmittanceShaper>(argc, argv, "admittance"); }
