# axis_agent --config: axis 0 of example1 only, nothing of the plant (written by dlc split)

role: axis_agent
name: example1
axis: 0
sample_time: 0.02
duration: 0.1
learning:
  rule: alternating
  eigenvalue: 0.66
  initial_input: desired
  output: position
axis_spec: {trajectory: s1, input_influence: 0.099}
protocol:
  mode: lockstep
  time_scale: 1
