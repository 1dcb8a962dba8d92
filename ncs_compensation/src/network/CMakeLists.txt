# The network emulator of the delay proxy: delay models, age model, trace replay, loss.
ncs_add_library(ncs_network age_schedule.cpp delay_trace.cpp emulator_options.cpp
                emulator_validation.cpp network_emulator.cpp)
target_link_libraries(ncs_network PUBLIC ncs_model)
