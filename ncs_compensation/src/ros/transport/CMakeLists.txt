# The loop's channels: TCPROS with bounded deserialization, or Cyclone DDS. idlc generates the C
# types of idl/ncs_loop.idl; only dds_channel.cpp includes them and <dds/dds.h>.
idlc_generate(TARGET ncs_loop_idl FILES ${PROJECT_SOURCE_DIR}/idl/ncs_loop.idl
              DEFAULT_EXTENSIBILITY final)
ncs_add_ros_library(ncs_ros_transport dds_channel.cpp loop_channel.cpp loop_queue_group.cpp)
target_link_libraries(ncs_ros_transport PUBLIC ncs_ros_runtime ncs_common
                      PRIVATE ncs_loop_idl CycloneDDS::ddsc)
