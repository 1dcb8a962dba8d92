# The nodes' few-line mains.
foreach(node controller actuator delay_proxy run_logger delay_monitor sensor)
  add_executable(${node}_node ${node}_node_main.cpp)
  target_link_libraries(${node}_node ncs_ros_node)
  install(TARGETS ${node}_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()
# The nodelet manager of loop.launch composed:=true.
add_executable(loop_manager loop_manager_main.cpp)
target_link_libraries(loop_manager ncs_ros_runtime)
install(TARGETS loop_manager RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
