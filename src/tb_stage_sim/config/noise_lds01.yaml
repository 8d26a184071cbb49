# lds01: the LDS-01 datasheet (ROBOTIS e-Manual, LDS-01 appendix): distance precision ±10 mm from 120 to 499 mm and
# ±3.5 % from 500 to 3,500 mm; accuracy ±15 mm / ±5.0 %. One convention at every range: a ± figure bounds 2σ
# (95 % of readings), and precision is the random scatter one scan to the next (accuracy, a per-unit bias, is
# not noise): σ = 5 mm below 0.5 m, 1.75 % of the range from 0.5 m. The real driver reports no return as 0.0.
# Odometry: the same few percent of wheel slip as `stress` (no datasheet gives it).
lidar:
  noise_std: 0.005
  noise_rel: 0.0175
  noise_split: 0.5
  no_return: zero
odom_noise:
  linear: 0.05
  angular: 0.08
