# Messages <-> core types, and ROS parameters as YAML for the core's readers.
ncs_add_ros_library(ncs_ros_convert msg_conversions.cpp param_yaml.cpp)
target_link_libraries(ncs_ros_convert PUBLIC ncs_loop)
