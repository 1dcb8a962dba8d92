# The loop's nodes: thin adapters over the core.
ncs_add_ros_library(ncs_ros_node actuator_node.cpp actuator_diagnostics.cpp actuator_options.cpp
                    controller_node.cpp delay_proxy_node.cpp run_logger_node.cpp delay_monitor_node.cpp
                    sensor_node.cpp)
target_link_libraries(ncs_ros_node PUBLIC ncs_ros_loop_node ncs_ros_transport ncs_ros_convert
                      ncs_ros_bag ncs_monitor ncs_stability)
