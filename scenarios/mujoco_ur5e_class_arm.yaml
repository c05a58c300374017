# A six-joint arm of the UR5e's class in 3D with gravity (models/ur5e_class_arm.xml: the
# published DH lengths and link masses, capsule links), stepped with MuJoCo; six axes, each
# learning from its own joint only. Gravity is a repetitive disturbance the learning removes.
name: mujoco_ur5e_class_arm
repetitions: 51
sample_time: 0.1         # T [s]: 100 steps of the model's 1 ms timestep
duration: 1.0
tolerance: 0.0
plant:
  type: mujoco
  model: models/ur5e_class_arm.xml
  joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  # Servo gains, this scenario's choice (not UR's): stiffer at the heavy joints, soft at the
  # light wrist, whose small inertia would make a stiff servo too fast for the 1 ms step.
  kp: [400, 800, 400, 40, 40, 4]    # N m/rad
  kd: [40, 80, 40, 2, 2, 0.1]       # N m s/rad
  units: [rad, rad, rad, rad, rad, rad]
axes:                    # the arm starts on the trajectory (no keyframe, qpos or qvel)
  - {trajectory: s2, scale: 0.5}                 # shoulder_pan: 0 to 0.5 rad
  - {trajectory: s1, scale: 0.5, offset: -0.5}   # shoulder_lift: -0.5, out and back
  - {trajectory: s1, scale: 0.5}                 # elbow
  - {trajectory: s2, scale: 0.3}                 # wrist_1
  - {trajectory: s1, scale: 0.3}                 # wrist_2
  - {trajectory: s2, scale: 0.3}                 # wrist_3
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
