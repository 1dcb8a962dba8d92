# The paper reproduction on the control channel: the age model with the scenario's age chain
# (delay.states, delay.transition_matrix, delay.initial_state), seed and first_k = -warmup_steps,
# all taken from the scenario when not given here, so the actuator applies exactly the age
# sequence the offline simulator draws (Scenario::sampleAges(seed)). See delay_proxy.yaml.
delay: {model: age}
