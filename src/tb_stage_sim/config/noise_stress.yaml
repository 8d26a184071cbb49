# stress: the LDS-01 datasheet's accuracy bounds read as noise (0.015 m + 1 % of range: the near bound as 1σ, the far 5 % as ~3σ)
# and a few percent of wheel slip. The harshest profile; `realistic` is its old name (noise_realistic.yaml, a link).
lidar:
  noise_std: 0.015
  noise_rel: 0.01
  no_return: zero
odom_noise:
  linear: 0.05
  angular: 0.08
