# Noise-free sensors and odometry: exact geometry, for tests and for the paper's Gazebo-like arena runs.
lidar:
  noise_std: 0.0
  noise_rel: 0.0
odom_noise:
  linear: 0.0
  angular: 0.0
