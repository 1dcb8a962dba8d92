# The command-line tools' few-line mains.
add_executable(simulate_scenario simulate_scenario_main.cpp)
target_link_libraries(simulate_scenario ncs_evaluation ncs_cli)
add_executable(replay_check replay_check_main.cpp)
target_link_libraries(replay_check ncs_evaluation ncs_cli)
add_executable(check_stability check_stability_main.cpp)
target_link_libraries(check_stability ncs_stability)
add_executable(design_gain design_gain_main.cpp)
target_link_libraries(design_gain ncs_design)
add_executable(fit_delay_chain fit_delay_chain_main.cpp)
target_link_libraries(fit_delay_chain ncs_ros_bag)
add_executable(bag_to_results bag_to_results_main.cpp)
target_link_libraries(bag_to_results ncs_ros_bag)
add_executable(evaluate_delay_monitor evaluate_delay_monitor_main.cpp)
target_link_libraries(evaluate_delay_monitor ncs_monitor)
# /clock at a chosen rate, for runs under /use_sim_time (rostest sim_time_loop.test).
add_executable(sim_clock sim_clock_main.cpp)
target_link_libraries(sim_clock ncs_ros_runtime)
install(TARGETS simulate_scenario replay_check check_stability design_gain fit_delay_chain bag_to_results
                evaluate_delay_monitor sim_clock
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
