# Shared by every library: matrix text format, the YAML reader, stamp checks, resource bounds,
# ConfigError, Rng, the chi-square distribution.
ncs_add_library(ncs_common chi_square.cpp matrix_format.cpp resource_bound.cpp stamp_check.cpp
                yaml_reader.cpp)
target_include_directories(ncs_common PUBLIC ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(ncs_common PUBLIC Eigen3::Eigen ${YAML_CPP_LIBRARIES})
