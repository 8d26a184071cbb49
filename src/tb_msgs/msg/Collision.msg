# The robot disc touched world geometry during the last control period; it stopped at the contact.
std_msgs/Header header          # stamp: sim time at the end of the period; frame_id: the world frame
geometry_msgs/Point contact     # closest point of the geometry that was hit
geometry_msgs/Pose2D robot      # ground-truth robot pose when it stopped
