# The delay-chain fit (Ceres): age logs, maximum likelihood, the fit report and tool.
ncs_add_library(ncs_fit age_log_reader.cpp fit_report.cpp fit_tool.cpp horizon_advice.cpp
                markov_fit.cpp matrix_power.cpp transition_statistics.cpp)
target_link_libraries(ncs_fit PUBLIC ncs_model ncs_cli ncs_common Ceres::ceres)
