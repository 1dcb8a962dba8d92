# Stability analysis: extended model, mean-square test, LMI (18) by CSDP (libsdp-dev). CSDP is
# included only by csdp_solver.cpp and only ever runs in a forked child (isolated_call.cpp).
ncs_add_library(ncs_stability csdp_solver.cpp extended_model.cpp isolated_call.cpp lmi_compact.cpp lmi_condition.cpp
                monte_carlo.cpp ms_stability.cpp stability_analysis.cpp stability_tool.cpp)
target_link_libraries(ncs_stability PUBLIC ncs_results ncs_cli PRIVATE sdp lapack blas m)
