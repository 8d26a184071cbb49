# Fig. 4 protocols: the paper's open choices (docs/method.md) as named variants over the training config.
# `train` is merged over tb_dql_agent's config/train.yaml for every method and seed (run.seed, run.episodes and
# exploration.method are the runner's); `noise` is a tb_stage_sim noise profile (noise:=NAME on sim.launch).
default: paper
common:            # under every variant's train
  run: {greedy_every: 100, greedy_episodes: 20}
variants:
  paper:
    description: "the default protocol: Gazebo's LDS noise (the paper's simulator), today's readings of §3.3"
    noise: gazebo
  noise_free:
    description: "exact geometry, as the Fig. 4 runs in docs/results.md"
    noise: none
  episode_rate:
    description: "goal rate of this episode alone (goals reached / goals assigned in it)"
    train: {exploration: {goal_rate: episode}}
  window_rate:
    description: "goal rate over the last 50 episodes"
    train: {exploration: {goal_rate: window, goal_rate_window: 50}}
  subtractive:
    description: "ε steps of the dynamic rule are ∓0.01, not ×(1 ∓ 0.01)"
    train: {exploration: {epsilon_step: subtractive}}
  episode_subtractive:
    description: "this episode's goal rate and ∓0.01 steps together"
    train: {exploration: {goal_rate: episode, epsilon_step: subtractive}}
  per_streak:
    description: "a streak of same-side turns is one violation, however long"
    train: {exploration: {violation_count: streak}}
  robotis_learner:
    description: "ROBOTIS turtlebot3_dqn's learner: raw inputs, timeouts terminal, target sync per episode, lecun_uniform, loss on all outputs"
    train: {learner: {robotis: true}}
  robotis_goals:
    description: "ROBOTIS's stage-1 goal grid"
    train: {task: {goal_sampling: robotis}}
  robotis:
    description: "ROBOTIS's learner and goal grid together"
    train: {learner: {robotis: true}, task: {goal_sampling: robotis}}
