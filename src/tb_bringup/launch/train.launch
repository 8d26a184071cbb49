<launch>
  <!-- Train the DQL agent through the ROS graph: simulator (lockstep by default) + agent node. -->
  <arg name="method" default="dynamic" doc="exploration: static, scenario or dynamic"/>
  <arg name="seed" default="0"/>
  <arg name="episodes" default="818"/>
  <arg name="world" default="arena_4x4"/>
  <arg name="mode" default="lockstep" doc="simulator timing: lockstep or realtime"/>
  <arg name="noise" default="none" doc="simulator noise profile: none, gazebo, lds01 or stress (docs/method.md)"/>
  <arg name="config" default="$(find tb_dql_agent)/config/train.yaml"/>
  <arg name="out" default="$(env PWD)/runs/ros_$(arg method)_s$(arg seed)" doc="metrics.csv and checkpoint.pt"/>
  <arg name="resume" default="false" doc="continue from out/checkpoint.pt"/>
  <arg name="evaluate" default="" doc="path of a checkpoint: greedy evaluation instead of training"/>
  <arg name="pose_frame" default="" doc="empty: pose from /odom; a frame: pose from tf frame -> base_footprint"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <arg name="required" default="true" doc="shut the launch down when training ends"/>
  <arg name="respawn" default="false" doc="restart the agent if it dies; with resume:=true it continues the run"/>
  <arg name="overrides" default="{}" doc="YAML mapping merged over the config, e.g. {learner: {replay_capacity: 50000}}"/>
  <arg name="record" default="false" doc="record a bag of scan, odom, commands, arbiter state, goal, metrics, map, tf"/>
  <arg name="robotis_topics" default="false" doc="also /get_action and /result as turtlebot3_dqn publishes them"/>
  <arg name="view" default="false" doc="write a live PNG view to OUT/view/live.png every view_period wall s"/>
  <arg name="view_period" default="2.0"/>
  <arg name="bag" default="$(arg out)/run.bag" doc="where record:=true writes the bag"/>
  <arg name="bag_lz4" default="false" doc="record: LZ4-compressed chunks"/>
  <arg name="bag_split_size" default="0" doc="record: MB per file (BAG_0.bag, ...; read back as BAG); 0: one file"/>
  <arg name="bag_split_duration" default="" doc="record: time per file (e.g. 10m) instead of bag_split_size"/>

  <include file="$(find tb_stage_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="noise" value="$(arg noise)"/>
  </include>
  <include file="$(find tb_dql_agent)/launch/agent.launch">
    <arg name="method" value="$(arg method)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="evaluate" value="$(arg evaluate)"/>
    <arg name="pose_frame" value="$(arg pose_frame)"/>
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="robotis_topics" value="$(arg robotis_topics)"/>
  </include>
  <include if="$(arg view)" file="$(find tb_bringup)/launch/live_view.launch">
    <arg name="out" value="$(arg out)/view"/>
    <arg name="period" value="$(arg view_period)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="pose_frame" value="$(arg pose_frame)"/>
  </include>
  <include if="$(arg record)" file="$(find tb_bringup)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="lz4" value="$(arg bag_lz4)"/>
    <arg name="split_size" value="$(arg bag_split_size)"/>
    <arg name="split_duration" value="$(arg bag_split_duration)"/>
  </include>
</launch>
