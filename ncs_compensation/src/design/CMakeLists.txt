# Gain design: discrete LQR and the design_gain tool (LQR for the scenario, the search for the
# largest robustness margin of (18) by the stability analysis; issue 16 item 5).
ncs_add_library(ncs_design lqr.cpp gain_design.cpp design_gain_tool.cpp)
target_link_libraries(ncs_design PUBLIC ncs_common ncs_stability)
