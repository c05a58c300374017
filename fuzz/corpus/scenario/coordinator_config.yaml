# coordinator --config: repetitions, p and T, nothing of the dynamics or of learning (dlc split scenarios/example1.yaml --set duration=0.1)

role: coordinator
name: example1
title: example1 duration=0.1
repetitions: 51
sample_time: 0.02
duration: 0.1
tolerance: 0
axes: 2
plots:
  repetitions:
    - 1
    - 2
    - 3
    - 5
    - 10
    - 51
protocol:
  mode: lockstep
  time_scale: 1
