# The delay monitor's live estimate of the age chain P^r (eq. (6)) on its sliding window, the
# change test against the configured chain, the horizon advice and the live stability verdict
# (docs/monitor.md). Matrices are row-major n x n over `states`.
Header header                 # header.stamp = when the estimate was computed
int64 k_first                 # first and last sample index in the window
int64 k_last
int64[] states                # ages of the chain's states
float64[] transition_matrix   # estimated P (row-normalized window counts, structural zeros 0)
float64[] ci_lower            # two-sided intervals at `confidence` (the fit's, markov_fit.h)
float64[] ci_upper
float64 confidence
float64[] counts              # one-step transition counts in the window
float64[] stationary          # of the estimated P
int64 transitions             # pairs in the window
int64 censored_in_window      # ages above the top state, counted as the top state
# Change test (likelihood ratio G against the configured chain), the last one that ran
bool tested                   # false until the window is full enough (min_fill)
float64 statistic             # G (inf: a transition the configured chain forbids)
int32 dof
float64 p_value
float64 alpha                 # false-alarm probability per test
float64 threshold             # G threshold at alpha for dof
bool alarm                    # p_value < alpha: the network is not the configured one
int64 tests                   # tests since start
int64 alarms                  # alarming tests since start
# Horizon advice: Pr{age > H} for H = 1..10 under the estimated stationary distribution
float64[] p_held
bool[] p_held_exact           # false: an upper bound (H >= top state of a censored window)
float64 hold_target
int32 advised_horizon         # smallest H with p_held <= hold_target, -1 when none <= 10
# Live stability: mean-square test of the nominal loop on the estimated chain (ms_stability.h)
bool stability_known          # false until the first test finished
float64 ms_radius             # rho(T); stable iff < 1
float64 ms_margin             # 1 - rho(T)
int32 horizon_configured      # the controller's H (scenario)
# Counters since start (AgeWindowCounters)
int64 samples
int64 no_packet
int64 not_a_state
int64 censored
int64 gaps
int64 missing
int64 out_of_order
int64 receipts_accepted       # control receipts of the actuator with verdict accepted
int64 receipts_dropped        # control receipts with another verdict
