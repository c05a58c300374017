# Example 2 of the paper (eqs. 31-34): a polar robot in the horizontal plane with joint PD
# servos; learning adds u0 (force on r) and u1 (torque on θ) through a zero-order hold.
name: example2
repetitions: 51
sample_time: 0.1         # T [s]: p = 10 (0.05 and 0.04 show the larger transients)
duration: 1.0
tolerance: 0.0
plant:
  type: polar_robot
  model: nonlinear       # nonlinear | linearized
  mass_base: 39.28       # mB [kg]
  mass_load: 10.0        # mL [kg] (paper-spec §4: the set consistent with the printed gains)
  load_offset: 0.6       # ℓ [m]
  inertia: 1.93          # I3 [kg m^2]
  kp_r: 985.6            # servo gains of eq. 32
  kd_r: 443.5
  kp_theta: 450.9
  kd_theta: 182.2
  integration_tolerance: 1.0e-11
axes:
  - {trajectory: s1, offset: 0.4}   # r*(t) = 0.4 + s1(t) [m]
  - {trajectory: s2}                # θ*(t) = s2(t) [rad]
learning:
  rule: alternating
  eigenvalue: 0.66
  initial_input: zero    # repetition 1 is feedback only
  output: position       # position | velocity
  refuse_unstable: false
limits:                  # a run beyond them stops (exit 1) instead of running on to inf
  max_error: 1.0e+20     # far above any converging run's transient (T = 0.02 s: max|e| 5e6,
  max_input: 1.0e+20     # |u| 2e11), far below what a double holds (1.8e308)
plots:
  repetitions: [1, 2, 3, 5, 10, last]   # repetition numbers; `last` is the final one
