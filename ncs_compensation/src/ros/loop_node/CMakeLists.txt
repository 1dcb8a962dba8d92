# The loop nodes' common lifecycle: threads, counters, diagnostics, shutdown (node or nodelet).
ncs_add_ros_library(ncs_ros_loop_node loop_node_base.cpp)
target_link_libraries(ncs_ros_loop_node PUBLIC ncs_ros_runtime ncs_ros_transport ncs_ros_convert)
