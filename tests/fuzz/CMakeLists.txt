# libFuzzer harnesses (tests/fuzz), built with clang from the core libraries' own source lists
# (their SOURCES property): one list of sources, instrumented with -fsanitize=fuzzer,address,
# undefined so that coverage guides the fuzzer into the validators themselves. The workspace's
# compiler is gcc, so clang runs as custom commands; target ncs_fuzzers, not part of all (the fuzz
# test depends on it). Without clang++ there is no target and the fuzz test reports a skip.
find_program(NCS_FUZZ_CXX NAMES clang++)
if(NOT NCS_FUZZ_CXX)
  message(STATUS "ncs_tests: clang++ not found, the fuzz harnesses are not built")
  return()
endif()
set(NCS_FUZZ_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(NCS_FUZZ_FLAGS -std=c++17 -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -I${ncs_compensation_SOURCE_DIR}/include -I${CATKIN_DEVEL_PREFIX}/include
    -I/usr/include/eigen3)
# The libraries the harnesses exercise (packet: loop + ros/convert; csv: fit, network; scenario: loop,
# with the estimator block it parses: estimation).
set(NCS_FUZZ_LIBRARIES ncs_common ncs_cli ncs_model ncs_estimation ncs_loop ncs_network ncs_fit
    ncs_ros_convert)
set(objects)
foreach(lib ${NCS_FUZZ_LIBRARIES})
  get_target_property(lib_sources ${lib} SOURCES)
  get_target_property(lib_dir ${lib} SOURCE_DIR)
  foreach(source ${lib_sources})
    get_filename_component(name ${source} NAME_WE)
    set(object ${NCS_FUZZ_DIR}/obj/${lib}_${name}.o)
    add_custom_command(OUTPUT ${object}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${NCS_FUZZ_DIR}/obj
      COMMAND ${NCS_FUZZ_CXX} ${NCS_FUZZ_FLAGS} -fsanitize=fuzzer-no-link -c ${lib_dir}/${source} -o ${object}
      DEPENDS ${lib_dir}/${source} IMPLICIT_DEPENDS CXX ${lib_dir}/${source}
      COMMENT "fuzz: ${lib} ${source} (clang)" VERBATIM)
    list(APPEND objects ${object})
  endforeach()
endforeach()
# An archive: each harness links only the objects it needs (param_yaml's roscpp is not needed).
set(archive ${NCS_FUZZ_DIR}/libncs_fuzz_core.a)
add_custom_command(OUTPUT ${archive}
  COMMAND ${CMAKE_COMMAND} -E remove -f ${archive}
  COMMAND ${CMAKE_AR} qcs ${archive} ${objects}
  DEPENDS ${objects} COMMENT "fuzz: libncs_fuzz_core.a" VERBATIM)
set(harnesses)
foreach(h packet csv scenario)
  set(harness ${NCS_FUZZ_DIR}/fuzz_${h})
  add_custom_command(OUTPUT ${harness}
    COMMAND ${NCS_FUZZ_CXX} ${NCS_FUZZ_FLAGS} -fsanitize=fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${h}.cpp
            ${archive} -lceres -lglog -lyaml-cpp -lrostime -lroscpp_serialization -lcpp_common -o ${harness}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${h}.cpp ${archive}
    IMPLICIT_DEPENDS CXX ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${h}.cpp
    COMMENT "fuzz: fuzz_${h} (clang)" VERBATIM)
  list(APPEND harnesses ${harness})
endforeach()
add_custom_target(ncs_fuzzers DEPENDS ${harnesses})
add_dependencies(ncs_fuzzers ncs_compensation_generate_messages_cpp)
