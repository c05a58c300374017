# The polar robot, linearized, learning from velocity, on a realtime clock ten times faster.
name: robot_realtime
repetitions: 2
sample_time: 0.01
duration: 0.05
plant: {type: polar_robot, model: linearized, mass_load: 5, integration_tolerance: 1e-9}
axes:
  - {trajectory: s1}
  - {trajectory: s2, input_influence: 0.5}
learning: {rule: integral, eigenvalue: 0.5, initial_input: zero, output: velocity}
protocol: {mode: realtime, time_scale: 0.1}
