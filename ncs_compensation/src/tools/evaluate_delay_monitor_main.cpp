// evaluate_delay_monitor: false alarms per hour and detection delay of the delay monitor.
#include <iostream>

#include "ncs_compensation/monitor/monitor_evaluation.h"

int main(int argc, char** argv) {
  return ncs::runEvaluateDelayMonitor(argc, argv, std::cout, std::cerr);
}
