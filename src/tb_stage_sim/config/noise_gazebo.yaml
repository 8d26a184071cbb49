# gazebo: TurtleBot3's Gazebo model, the paper's simulator (turtlebot3_burger.gazebo.xacro, noetic): the LDS ray
# sensor adds Gaussian noise of mean 0, stddev 0.01 m to every range; odometry comes from the world pose
# (odometrySource world), so it does not drift; a ray without a hit reads inf.
lidar:
  noise_std: 0.01
  noise_rel: 0.0
  noise_split: 0.0
  no_return: inf
odom_noise:
  linear: 0.0
  angular: 0.0
