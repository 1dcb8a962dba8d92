# run_logger_node private parameters (~). It reads the scenario under `scenario` and subscribes,
# for each variant, /<variant>/plant/measurement, /<variant>/actuator/applied, the nodes'
# /<variant>/<node>/counters and /<variant>/proxy_{measurement,control}/events.

# Variants (namespaces) to log, a list of delay_free | uncompensated | compensated.
# Default all three.
variants: [delay_free, uncompensated, compensated]

# Results directory (required): the results contract is written there (see README).
output_dir: /tmp/ncs_results

# Seconds to wait for a complete run before writing what arrived (>= 0; 0 = wait until every
# instant k = -W..N is logged or the node is stopped). Missing instants are counted and reported.
timeout_s: 0

# Exit after writing (default true), which ends a launch where the logger is required="true".
exit_when_done: true

# Diagnostics (docs/ros_loop.md): one status on /diagnostics named after the node: OK while
# logging and once the results are written complete, ERROR when they were written with instants
# missing. The run logger has no counters: only diagnostics/period_s applies (update period, s,
# 0.05..60, default 1.0); the drop and miss thresholds of the other nodes are accepted and unused.
diagnostics:
  period_s: 1.0
