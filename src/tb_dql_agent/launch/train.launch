<launch>
  <!-- Train the DQL agent through the ROS graph: simulator (lockstep by default) + agent node. -->
  <arg name="method" default="dynamic" doc="exploration: static, scenario or dynamic"/>
  <arg name="seed" default="0"/>
  <arg name="episodes" default="818"/>
  <arg name="world" default="arena_4x4"/>
  <arg name="mode" default="lockstep" doc="simulator timing: lockstep or realtime"/>
  <arg name="noise" default="none" doc="simulator noise profile: none or realistic"/>
  <arg name="config" default="$(find tb_dql_agent)/config/train.yaml"/>
  <arg name="out" default="$(env PWD)/runs/ros_$(arg method)_s$(arg seed)" doc="metrics.csv and checkpoint.pt"/>
  <arg name="resume" default="false" doc="continue from out/checkpoint.pt"/>
  <arg name="evaluate" default="" doc="path of a checkpoint: greedy evaluation instead of training"/>
  <arg name="required" default="true" doc="shut the launch down when training ends"/>
  <arg name="overrides" default="{}" doc="YAML mapping merged over the config, e.g. {learner: {replay_capacity: 50000}}"/>
  <arg name="pose_frame" default="" doc="empty: pose from /odom; a frame (map): pose from tf frame -> base_footprint"/>
  <arg name="cmd_vel_topic" default="/cmd_vel" doc="where the agent's command goes (/dql/cmd_vel behind an arbiter)"/>

  <include file="$(find tb_stage_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="noise" value="$(arg noise)"/>
  </include>
  <node pkg="tb_dql_agent" type="dql_agent_node" name="dql_agent" output="screen" required="$(arg required)">
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <param name="config" value="$(arg config)"/>
    <param name="method" value="$(arg method)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="world" value="$(arg world)"/>
    <param name="out" value="$(arg out)"/>
    <param name="resume" value="$(arg resume)"/>
    <param name="evaluate" value="$(arg evaluate)"/>
    <param name="reset" value="service"/>
    <param name="pose_frame" value="$(arg pose_frame)"/>
    <param name="goal_frame" value="$(eval arg('pose_frame') or 'odom')"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
  </node>
</launch>
