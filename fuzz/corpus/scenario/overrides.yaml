# Example 1 shortened, changed by "#set" lines (the fuzzer passes them as --set overrides).
#set plant.coupling=5
#set axes.1.gain=3
#set plots.repetitions=[1,2,last]
#set protocol.mode=batch
name: overrides
repetitions: 3
sample_time: 0.02
duration: 0.1
plant:
  type: coupled_lti
  subsystems:
    - {A: [[0.905]], B: [[1.0]], C: [[0.099]]}
    - {A: [[0.923]], B: [[1.0]], C: [[0.077]]}
  coupling_matrix: [[0.0, 1.0], [0.0, 0.0]]
axes:
  - {trajectory: s1, offset: 0.1, scale: 2}
  - {trajectory: s2}
limits: {max_error: 10, max_input: 100}
