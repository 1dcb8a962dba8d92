# diagnostic_aggregator analyzers of the ncs loops (docs/ros_loop.md "Diagnostics"). Loaded into
# the aggregator_node's private namespace by paper.launch / single_loop.launch with
# diagnostics_aggregator:=true; the aggregator reads /diagnostics and publishes
# /diagnostics_agg (rqt_robot_monitor shows it as a tree) and /diagnostics_toplevel_state.
# Every loop node publishes one status named "<node>: loop", e.g. "compensated/actuator: loop".
#   pub_rate: aggregated publications per second (Hz, > 0; aggregator default 1.0).
#   analyzers/<group>: one GenericAnalyzer per loop namespace (variant), matching the node
#     status names by prefix (startswith), shown under `path`; timeout: a status older than
#     this (s) turns stale (default 5).
#   The run logger is at the top level (/run_logger).
pub_rate: 1.0
analyzers:
  delay_free:
    type: diagnostic_aggregator/GenericAnalyzer
    path: delay_free
    startswith: ['delay_free/']
    timeout: 5.0
  uncompensated:
    type: diagnostic_aggregator/GenericAnalyzer
    path: uncompensated
    startswith: ['uncompensated/']
    timeout: 5.0
  compensated:
    type: diagnostic_aggregator/GenericAnalyzer
    path: compensated
    startswith: ['compensated/']
    timeout: 5.0
  run_logger:
    type: diagnostic_aggregator/GenericAnalyzer
    path: run_logger
    startswith: ['run_logger: ']
    timeout: 5.0
