# The nodes' few-line mains.
foreach(node controller actuator delay_proxy run_logger delay_monitor sensor)
  add_executable(${node}_node ${node}_node_main.cpp)
  target_link_libraries(${node}_node ncs_ros_node)
  install(TARGETS ${node}_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()
