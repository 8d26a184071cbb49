<?xml version="1.0"?>
<package format="3">
  <name>tb_dql_agent</name>
  <version>0.1.0</version>
  <description>Deep Q-Learning agent for TurtleBot3 navigation with static, scenario-based and dynamic epsilon.</description>
  <maintainer email="dev@tb-dql.invalid">tb_dql developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>tb_msgs</depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>  <!-- fused.py: the update's compiled passes -->
  <exec_depend>python3-threadpoolctl</exec_depend>  <!-- fused.py: numpy's BLAS on one thread -->
  <exec_depend>python3-scipy-openblas64-pip</exec_depend>  <!-- openblas.py: OpenBLAS with named kernels -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>tb_common</exec_depend>
  <exec_depend>tb_slam</exec_depend>  <!-- OccupancyGrid conversion for goals on /map -->
  <exec_depend>actionlib</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>python3-torch</exec_depend>
  <exec_depend>python3-tensorboard-pip</exec_depend>  <!-- torch.utils.tensorboard: scalars per episode -->
  <!-- tb_stage_sim also at run time for ~goal_source: world (simulation only; imported where it is chosen) -->
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>tb_stage_sim</test_depend>
</package>
