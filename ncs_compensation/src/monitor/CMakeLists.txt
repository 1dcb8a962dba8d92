# The delay monitor's core (issue 16): windowed age-chain estimate, change test, horizon advice.
ncs_add_library(ncs_monitor age_window.cpp chain_estimate.cpp delay_monitor.cpp monitor_config.cpp
                monitor_evaluation.cpp)
target_link_libraries(ncs_monitor PUBLIC ncs_fit ncs_loop ncs_cli)
