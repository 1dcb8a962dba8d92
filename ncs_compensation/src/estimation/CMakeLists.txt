# State estimation (issue 26): the discrete Riccati solver (also the LQR's, design/) and the
# steady-state Kalman filter of the scenario's estimator block, with its NIS health test.
ncs_add_library(ncs_estimation riccati.cpp steady_state_kalman.cpp nis_monitor.cpp sample_estimator.cpp)
target_link_libraries(ncs_estimation PUBLIC ncs_common)
