# The nodes' common main: signals, sim time, real-time priority.
ncs_add_ros_library(ncs_ros_runtime node_runner.cpp)
target_link_libraries(ncs_ros_runtime PUBLIC ncs_cli)
