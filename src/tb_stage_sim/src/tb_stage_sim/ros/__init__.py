"""tb_stage_sim's ROS side: the nodes. Imports rospy; the simulator core never does."""
