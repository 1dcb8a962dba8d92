# Command-line parsing shared by the tools and the nodes' runner.
ncs_add_library(ncs_cli cli_args.cpp tool_runner.cpp)
target_link_libraries(ncs_cli PUBLIC ncs_common)
