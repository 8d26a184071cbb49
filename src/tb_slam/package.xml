<?xml version="1.0"?>
<package format="3">
  <name>tb_slam</name>
  <version>0.1.0</version>
  <description>GMapping-like 2D SLAM (Rao-Blackwellized particle filter), localization on a saved map, map saver and map server.</description>
  <maintainer email="dev@tb-dql.invalid">tb_dql developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>tb_common</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>tb_stage_sim</test_depend>
</package>
