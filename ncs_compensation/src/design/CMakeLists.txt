# Gain design: the LQR gain (estimation/riccati.h) for the scenario and the design_gain tool (the
# search for the largest robustness margin of (18) by the stability analysis; issue 16 item 5).
ncs_add_library(ncs_design gain_design.cpp design_gain_tool.cpp)
target_link_libraries(ncs_design PUBLIC ncs_common ncs_estimation ncs_stability)
