<?xml version="1.0"?>
<package format="3">
  <name>tb_common</name>
  <version>0.1.0</version>
  <description>What every tb_dql package shares: typed-config helpers and ConfigError, SE(2) pose algebra, the
    TurtleBot3 Burger's constants (ROS-free), and in tb_common.ros the stamp, tf and graph rules of the nodes.</description>
  <maintainer email="dev@tb-dql.invalid">tb_dql developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- tb_common.ros only -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
