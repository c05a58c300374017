# Example 1 of the paper (eq. 30): two first-order subsystems, coupled through `a`.
# x(k+1) = [[0.905, a], [0, 0.923]] x(k) + u(k),  y = diag(0.099, 0.077) x.
name: example1
repetitions: 51
sample_time: 0.02        # T [s]
duration: 1.0            # maneuver [s]: p = 50
tolerance: 0.0           # stop early when every axis's max|e| is below this (0: run all)
plant:
  type: coupled_lti
  subsystems:
    - {A: [[0.905]], B: [[1.0]], C: [[0.099]]}
    - {A: [[0.923]], B: [[1.0]], C: [[0.077]]}
  coupling: 0.5          # Example 1's a (0, 0.5, 5 in the paper)
  coupling_matrix: [[0.0, 1.0], [0.0, 0.0]]   # a enters A(0,1): x1 drives x0
axes:
  - {trajectory: s1}
  - {trajectory: s2}
learning:
  rule: alternating      # integral | alternating | alternating_eigenvalue | matrix
  eigenvalue: 0.66       # λ: φ_i = (1 - λ) / (C_i B_i)
  initial_input: desired # zero | desired
  output: position
  refuse_unstable: false
limits:                  # a run beyond them stops (exit 1) instead of running on to inf
  max_error: 1.0e+20     # far above any converging run's transient (the alternating rules at
  max_input: 1.0e+20     # small T reach 1e16), far below what a double holds (1.8e308)
plots:
  repetitions: [1, 2, 3, 5, 10, last]   # repetition numbers; `last` is the final one
