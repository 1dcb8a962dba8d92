# Gain design: discrete LQR (the start of the design_gain search, issue 16 item 5).
ncs_add_library(ncs_design lqr.cpp)
target_link_libraries(ncs_design PUBLIC ncs_common)
