"""What every tb_dql package shares. The top level is ROS-free (numpy, PyYAML); `tb_common.ros` imports rospy."""
