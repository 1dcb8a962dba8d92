// fit_delay_chain: the age chain P^r fitted to logged ages (docs/fit.md).
#include "ncs_compensation/fit/fit_tool.h"
#include "ncs_compensation/ros/bag/age_bag_reader.h"

int main(int argc, char** argv) {
  return ncs::runFitDelayChain(argc, argv, ncs::readAgeBag);
}
