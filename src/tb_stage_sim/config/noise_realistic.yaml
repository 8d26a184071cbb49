# LDS-01 datasheet accuracy and a few percent of wheel slip: what SLAM and the physical-maze protocol run with.
lidar:
  noise_std: 0.015
  noise_rel: 0.01
  no_return: zero
odom_noise:
  linear: 0.05
  angular: 0.08
