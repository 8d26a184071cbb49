<?xml version="1.0"?>
<package format="3">
  <name>tb_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services shared by the tb_dql packages (simulator events and services).</description>
  <maintainer email="dev@tb-dql.invalid">tb_dql developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
