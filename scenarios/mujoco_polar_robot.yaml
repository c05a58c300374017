# Example 2 of the paper (eqs. 31-34) with its polar robot given as a MuJoCo model
# (models/polar_robot.xml) instead of the built-in polar_robot plant: the same masses, the same
# joint PD servos of eq. 32 and the same learning, so its results match scenarios/example2.yaml's
# (tests/plants/mujoco_plant_test.cc compares the two plants).
name: mujoco_polar_robot
repetitions: 51
sample_time: 0.1         # T [s]: 100 steps of the model's 1 ms timestep
duration: 1.0
tolerance: 0.0
plant:
  type: mujoco
  model: models/polar_robot.xml   # relative to this file
  joints: [r, theta]              # axis 0 drives the slide r, axis 1 the hinge theta
  kp: [985.6, 450.9]              # servo gains of eq. 32: N/m, N m/rad
  kd: [443.5, 182.2]              # N s/m, N m s/rad
  units: [m, rad]                 # the joints' positions (velocities: m/s, rad/s)
axes:                    # (no keyframe, qpos or qvel: the robot starts on the trajectory)
  - {trajectory: s1, offset: 0.4}   # r*(t) = 0.4 + s1(t) [m]
  - {trajectory: s2}                # θ*(t) = s2(t) [rad]
learning:
  rule: alternating
  eigenvalue: 0.66
  initial_input: zero    # repetition 1 is feedback only
  output: position       # position | velocity
  refuse_unstable: false
limits:
  max_error: 1.0e+20
  max_input: 1.0e+20
plots:
  repetitions: [1, 2, 3, 5, 10, last]
