# The plant model, the delay chain, the set-point schedule and the m-step predictor (eqs. 7, 8).
ncs_add_library(ncs_model discretization.cpp markov_chain.cpp plant_model.cpp predictor.cpp
                          process_noise.cpp setpoint_schedule.cpp)
target_link_libraries(ncs_model PUBLIC ncs_common)
