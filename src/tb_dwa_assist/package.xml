<?xml version="1.0"?>
<package format="3">
  <name>tb_dwa_assist</name>
  <version>0.1.0</version>
  <description>Dynamic Window Approach planner (ROS-free C++17 library) and the DWA arbiter node that takes over from the DQN near obstacles.</description>
  <maintainer email="dev@tb-dql.invalid">tb_dql developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>tb_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <build_depend>pybind11-dev</build_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>tb_stage_sim</test_depend>
  <test_depend>tb_common</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-yaml</test_depend>
</package>
