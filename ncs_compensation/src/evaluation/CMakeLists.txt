# The results contract: metrics, the CSV/summary writer, and the replay of a run.
ncs_add_library(ncs_evaluation metrics.cpp replay.cpp results_writer.cpp)
target_link_libraries(ncs_evaluation PUBLIC ncs_loop)
