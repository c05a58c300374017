# Rule matrix: one axis with a full lower-triangular L, one with its first column (Toeplitz).
name: matrix_rule
repetitions: 2
sample_time: 0.5
duration: 1.5
plant:
  type: coupled_lti
  subsystems:
    - {A: 0.9, B: [1.0], C: [0.1]}
    - {A: [[1.6, -0.64], [1.0, 0.0]], B: [1.0, 0.0], C: [0.05, 0.0]}
axes:
  - {trajectory: s1, learning_matrix: [[1, 0, 0], [0.5, 1, 0], [0.25, 0.5, 1]]}
  - {trajectory: s2, learning_column: [2, 1, 0.5]}
learning: {rule: matrix, refuse_unstable: true}
