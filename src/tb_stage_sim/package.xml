<?xml version="1.0"?>
<package format="3">
  <name>tb_stage_sim</name>
  <version>0.1.0</version>
  <description>A 2D TurtleBot3 Burger + LDS-01 simulator that speaks the real robot's ROS interface (replaces Gazebo).</description>
  <maintainer email="dev@tb-dql.invalid">tb_dql developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>tb_msgs</depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>tb_common</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>tf2_ros</test_depend>
</package>
