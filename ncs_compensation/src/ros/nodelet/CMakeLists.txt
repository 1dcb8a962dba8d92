# The loop's nodes as nodelets (plugin library, nodelet_plugins.xml).
ncs_add_ros_library(ncs_nodelets loop_nodelets.cpp)
target_link_libraries(ncs_nodelets PUBLIC ncs_ros_node)
