# A two-link arm on the horizontal plane (models/two_link_arm.xml), stepped with MuJoCo: the
# shoulder and the elbow each follow a paper shape with a joint PD servo, and each axis learns
# from its own joint only, as in Example 2.
name: mujoco_two_link_arm
repetitions: 51
sample_time: 0.1         # T [s]: 100 steps of the model's 1 ms timestep
duration: 1.0
tolerance: 0.0
plant:
  type: mujoco
  model: models/two_link_arm.xml
  joints: [shoulder, elbow]
  kp: [50.0, 10.0]       # N m/rad
  kd: [10.0, 1.5]        # N m s/rad
  units: [rad, rad]
axes:                    # the arm starts on the trajectory
  - {trajectory: s1}     # shoulder*(t) = s1(t) [rad]: out to 0.5 and back
  - {trajectory: s2}     # elbow*(t) = s2(t) [rad]: 0 to 1
learning:
  rule: alternating
  eigenvalue: 0.66
  initial_input: zero
  output: position
  refuse_unstable: false
limits:
  max_error: 1.0e+20
  max_input: 1.0e+20
plots:
  repetitions: [1, 2, 3, 5, 10, last]
