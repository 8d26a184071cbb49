<?xml version="1.0"?>
<package format="3">
  <name>tb_bringup</name>
  <version>0.1.0</version>
  <description>Starts tb_dql's packages together: launch files for training, the DWA-assisted graph, the robot and
    SLAM mapping; the in-process runs (training, Fig. 4, Fig. 6, SLAM tours); the analysis of runs and bags; the
    whole-graph tests.</description>
  <maintainer email="dev@tb-dql.invalid">tb_dql developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>tb_common</exec_depend>
  <exec_depend>tb_msgs</exec_depend>
  <exec_depend>tb_stage_sim</exec_depend>
  <exec_depend>tb_slam</exec_depend>
  <exec_depend>tb_dwa_assist</exec_depend>
  <exec_depend>tb_dql_agent</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-lz4</exec_depend>
  <exec_depend>python3-torch</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-ray-pip</exec_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosbash</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-tensorboard-pip</test_depend>
  <test_depend>python3-threadpoolctl</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>std_msgs</test_depend>
</package>
