"""tb_bringup's nodes that need more than a few lines; these modules import rospy, the rest of tb_bringup does not."""
