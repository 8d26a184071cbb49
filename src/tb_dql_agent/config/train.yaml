# Training configuration (paper Table 1 and ROBOTIS stage 1); every field is in tb_dql_agent/config.py.
task:
  collision_distance: 0.13   # m, closest scan range that ends the episode (ROBOTIS)
  goal_tolerance: 0.2        # m
  max_steps: 500             # steps per episode (Table 1)
  reward_goal: 200.0
  reward_collision: -200.0
  goal_min_separation: 1.0   # m from the previous goal
  goal_min_robot_distance: 0.5
  goal_sampling: ours        # ours (the world's goal region) | robotis (turtlebot3_dqn's stage-1 grid)
learner:
  replay_capacity: 1000000   # Table 1
  replay_dtype: float32
  target_update: 2000        # optimizer steps between hard syncs (Table 1)
  gamma: 0.99
  learning_rate: 2.525e-4
  batch_size: 64
  learning_starts: 64
  optimizer: rmsprop         # rmsprop + mse as ROBOTIS; or adam + huber
  loss: mse
  assisted_replay: executed  # DWA-driven steps: executed (the action the command matches) | skip | dqn
  assisted_tolerance_v: 0.05 # m/s: executed, |v - 0.15| within this ...
  assisted_tolerance_w: 0.25 # rad/s: ... and |w - the action's turn rate| within this, else not stored
  takeover_penalty: 0.0      # off the reward of the DQN step after which the DWA took over (0: the paper)
  takeover_terminal: false   # true: that step is stored as a collision (reward_collision, terminal); the episode
                             # goes on under the DWA (docs/method.md; false: the paper)
  double_dqn: false
  dueling: false
  fused: true                # the hand-written update (fused.py) where it applies; false: autograd
  products: openblas-haswell # the update's matrix products: openblas-haswell (AVX2, the documented runs) |
                             # openblas-skylakex (AVX-512 CPUs: ~2x faster, other rounding) | numpy | torch (MKL);
                             # docs/benchmarks.md
  robotis: false             # true: turtlebot3_dqn's learner (raw inputs, terminal timeouts, per-episode target
                             # sync, lecun_uniform, loss on all outputs); docs/method.md
exploration:
  method: dynamic            # static | scenario | dynamic
  epsilon_start: 1.0
  epsilon_min: 0.05
  decay: 0.99
  violation_window: 7
  scenario_penalty: 4.5
  scenario_alpha: 1.0
  dynamic_goal_rate: 0.5
  dynamic_max_violations: 10
  dynamic_rate: 0.01
  goal_rate: cumulative      # what the dynamic rule reads: cumulative | episode | window (last goal_rate_window)
  goal_rate_window: 50
  epsilon_step: multiplicative  # the dynamic rule's 1 % steps: multiplicative (x0.99, x1.01) | subtractive (-/+0.01)
  violation_count: step      # step (every step of a streak from the 7th) | streak (once per streak)
run:
  episodes: 818
  seed: 0
  world: arena_4x4
  checkpoint_every: 50
  save_replay: false
  torch_threads: 1
  max_interruptions: 20   # episodes in a row a restarting node (ROS graph) may interrupt before training stops
  greedy_every: 0         # episodes between greedy evaluation rounds (greedy.csv); 0: none
  greedy_episodes: 20     # episodes per round, epsilon 0, no learning
  tensorboard: true       # TensorBoard scalars beside metrics.csv (tensorboard --logdir OUT)
  step_budget: 0          # also stop at the episode end where the agent's steps reach this (0: episodes only)
