# Stability analysis: extended model, mean-square test, LMI (18) by CSDP (libsdp-dev). CSDP is
# included only by csdp_solver.cpp and only ever runs in a forked child (isolated_call.cpp).
ncs_add_library(ncs_stability csdp_solver.cpp expected_cost.cpp extended_model.cpp isolated_call.cpp lmi_certificate.cpp lmi_compact.cpp
                lmi_condition.cpp lmi_reduced.cpp lmi_reference.cpp lmi_robustness.cpp
                monte_carlo.cpp ms_stability.cpp stability_analysis.cpp stability_tool.cpp)
target_link_libraries(ncs_stability PUBLIC ncs_evaluation ncs_cli PRIVATE sdp lapack blas m)
# csdpVersion(): the upstream version of the libsdp-dev package it is built against (dpkg's
# "6.2.0-4+b1" without epoch and Debian revision), read when CMake configures.
execute_process(COMMAND dpkg-query -W -f=\${Version} libsdp-dev OUTPUT_VARIABLE NCS_CSDP_PACKAGE_VERSION
                RESULT_VARIABLE NCS_CSDP_QUERY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT NCS_CSDP_QUERY EQUAL 0 OR NCS_CSDP_PACKAGE_VERSION STREQUAL "")
  message(FATAL_ERROR "libsdp-dev (CSDP) is not installed: run ncs setup")
endif()
string(REGEX REPLACE "^([0-9]+:)?([^-]+)(-.*)?$" "\\2" NCS_CSDP_VERSION "${NCS_CSDP_PACKAGE_VERSION}")
target_compile_definitions(ncs_stability PRIVATE NCS_CSDP_VERSION="${NCS_CSDP_VERSION}")
