# Benchmarks (docs/benchmarks.md): run by `ncs bench`, never by `ncs test`, which only checks that
# they start (bench_smoke). Target names are the programs the bench scripts call.

# Benchmark input generator for bench_fit.sh (not a test).
add_executable(generate_ages generate_ages.cpp)
ncs_test_executable(generate_ages)

find_package(benchmark REQUIRED)
add_executable(bench_compute bench_compute.cpp)
ncs_test_executable(bench_compute benchmark::benchmark)
add_executable(bench_timer_probe timer_probe.cpp)
target_link_libraries(bench_timer_probe pthread)
# The ROS probes: bare_pair.cpp is bench_bare_pair, loop_probe.cpp bench_loop_probe, ...
foreach(probe bare_pair loop_probe scale_probe hop_probe)
  add_executable(bench_${probe} ${probe}.cpp)
  ncs_test_executable(bench_${probe})
  add_dependencies(bench_${probe} ncs_compensation_generate_messages_cpp)
endforeach()

if(CATKIN_ENABLE_TESTING)
  # The benchmark binaries start and print their header (measures nothing).
  ncs_script_test(bench smoke test_bench_smoke.sh ARGS ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}
    DEPENDS bench_compute bench_bare_pair bench_loop_probe bench_scale_probe bench_timer_probe
            bench_hop_probe)
endif()
