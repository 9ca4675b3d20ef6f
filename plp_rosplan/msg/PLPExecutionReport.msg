# One event of one PLP module execution, published by plp_monitor (plp_rosplan.monitor).
# Every report about one execution has the same execution_id; numbers the PLP does not give are NaN.
string TRIGGERED=triggered
string WARNING=warning
string ENDED=ended

time stamp
string plp_name
string execution_id        # <plp_name>#<n>, n counting the module's executions since the monitor started
string event               # TRIGGERED, WARNING or ENDED
string source              # how the trigger was seen: "topic /cmd", "action goal /move_base", "dispatcher action 3"
diagnostic_msgs/KeyValue[] parameters   # the execution parameters of this run
float64 elapsed            # seconds since the trigger (0 at TRIGGERED, the runtime at ENDED)
string message             # the event in one readable line

# TRIGGERED: the PLP's estimate for this run, under the conditions that hold at the trigger.
float64 success_probability        # mean over the table rows that may apply
float64 success_probability_low    # range over those rows; low == high when it is known exactly
float64 success_probability_high
bool success_probability_exact     # true when the rows that apply were decided and agree
string[] unknown_conditions        # conditions that could not be decided at the trigger, and why
string[] failure_modes
float64[] failure_mode_probabilities   # one per failure_modes entry (mean over the rows that may apply)
string runtime_distribution        # runtime given success, e.g. "normal(8, 5)"; "unknown" if not computable
float64 expected_runtime
float64[] runtime_quantile_levels  # e.g. 0.5 0.9 0.95 0.99
float64[] runtime_quantiles        # seconds, one per level
string timeout                     # the time the run is given before it counts as timed out, and why

# WARNING: late (elapsed time past a runtime quantile), progress, concurrency, maintained, mutex, resource
string warning_kind

# ENDED: success, failure, timeout or preempted, and the PLP failure mode recognised ("" if none)
string outcome
string failure_mode
