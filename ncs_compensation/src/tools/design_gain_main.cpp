// design_gain: LQR gain for a scenario, optionally searched for the largest robustness margin of
// (18).
#include <iostream>

#include "ncs_compensation/design/design_gain_tool.h"

int main(int argc, char** argv) {
  return ncs::runDesignGain(argc, argv, std::cout, std::cerr);
}
