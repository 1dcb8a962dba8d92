# The loop's pieces: actuator buffer, output stage and command watch, measurement filter, the offline loop simulator, scenarios.
ncs_add_library(ncs_loop actuator_buffer.cpp actuator_output.cpp command_watch.cpp input_consistent.cpp loop_simulator.cpp measurement_filter.cpp scenario.cpp scenario_estimator.cpp scenario_model.cpp
                sensor_sampler.cpp)
target_link_libraries(ncs_loop PUBLIC ncs_model ncs_estimation)
