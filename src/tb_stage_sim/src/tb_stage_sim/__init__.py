"""ROS-free core of the tb_stage_sim 2D simulator (worlds, kinematics, collision, LiDAR, odometry)."""
