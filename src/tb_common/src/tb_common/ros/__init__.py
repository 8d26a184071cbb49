"""The nodes' shared ROS rules: stamps, tf and the graph. Imports rospy; the cores never import it."""
