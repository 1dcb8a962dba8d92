// check_stability: nominal mean-square test, LMI (18) and certificate check of a scenario.
#include <iostream>

#include "ncs_compensation/stability/stability_tool.h"

int main(int argc, char** argv) {
  return ncs::runCheckStability(argc, argv, std::cout, std::cerr);
}
