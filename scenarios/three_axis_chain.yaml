# Beyond the paper: three subsystems in a chain, one of them second order (a lightly damped
# mode), each coupled to the next. Shows that nothing in dlc is specific to two axes:
# `dlc launch` starts three agents, each hearing only its own axis.
name: three_axis_chain
repetitions: 80
sample_time: 0.02        # T [s]: p = 50
duration: 1.0
tolerance: 0.0
plant:
  type: coupled_lti
  subsystems:
    - {A: [[0.905]], B: [[1.0]], C: [[0.099]]}
    - {A: [[1.6, -0.64], [1.0, 0.0]], B: [[1.0], [0.0]], C: [[0.05, 0.0]]}   # 2nd order, double pole 0.8
    - {A: [[0.923]], B: [[1.0]], C: [[0.077]]}
  coupling: 0.3
  # state order: x0 | x1a, x1b | x2; x1a drives x0, x2 drives x1a
  coupling_matrix:
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
    - [0.0, 0.0, 0.0, 0.0]
    - [0.0, 0.0, 0.0, 0.0]
axes:
  - {trajectory: s1}
  - {trajectory: s2, scale: 0.5}
  - {trajectory: s2}
learning:
  rule: alternating
  eigenvalue: 0.66
  initial_input: desired
  output: position
  refuse_unstable: true
limits:                  # a run beyond them stops (exit 1) instead of running on to inf
  max_error: 1.0e+20     # far above any converging run's transient, far below what a double
  max_input: 1.0e+20     # holds (1.8e308)
plots:
  repetitions: [1, 2, 5, 10, 30, last]
