"""tb_slam's ROS side: the nodes and nav_msgs conversion. Imports rospy; the filter and map I/O never do."""
