# run_logger_node private parameters (~). It reads the scenario under `scenario` and subscribes,
# for each loop namespace NS, NS/plant/measurement, NS/actuator/applied, the nodes'
# NS/<node>/counters, NS/proxy_{measurement,control}/events and NS/{controller,actuator}/receipts.
# Each loop's files go to <output_dir>/<NS without the leading '/'>/ (e.g. lab/robot1/); loops.csv
# lists loop,role.

# Loops to log: a list of {namespace: NS, role: ROLE}. NS is a ROS namespace of any depth
# (e.g. /lab/robot1), absolute when it starts with '/', else resolved in the logger's namespace;
# each NS once. ROLE is the variant the loop runs: delay_free | uncompensated | compensated |
# consistent. Default (when neither loops nor variants is given): paper.launch's four loops,
# [{namespace: /delay_free, role: delay_free}, {namespace: /uncompensated, role: uncompensated},
#  {namespace: /compensated, role: compensated}, {namespace: /consistent, role: consistent}].
# loops: [{namespace: /lab/robot1, role: compensated}, {namespace: /lab/robot2, role: uncompensated}]

# Shorthand for loops named after their variant: a list of delay_free | uncompensated |
# compensated | consistent, each logged at /<variant> with that role. Give loops or variants, not both.
# variants: [delay_free, uncompensated, compensated]

# Results directory (required): the results contract is written there (docs/results_contract.md).
output_dir: /tmp/ncs_evaluation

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
