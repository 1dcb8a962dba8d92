# Bags: delay traces for the proxy, ages for the fit, runs into the results contract; both
# versions of AppliedControl.
ncs_add_ros_library(ncs_ros_bag age_bag_reader.cpp applied_control_bag.cpp delay_trace_bag.cpp
                    run_recorder.cpp)
target_link_libraries(ncs_ros_bag PUBLIC ncs_network ncs_evaluation ncs_fit ncs_ros_convert)
