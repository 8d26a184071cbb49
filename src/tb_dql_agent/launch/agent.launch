<launch>
  <!-- The DQL agent node alone: needs /scan, /odom (or tf) and a way to reset (simulator service, drive-home action). -->
  <arg name="method" default="dynamic" doc="exploration: static, scenario or dynamic"/>
  <arg name="seed" default="0"/>
  <arg name="episodes" default="818"/>
  <arg name="world" default="arena_4x4" doc="world whose free space goals are drawn from"/>
  <arg name="config" default="$(find tb_dql_agent)/config/train.yaml"/>
  <arg name="out" default="$(env PWD)/runs/ros_$(arg method)_s$(arg seed)" doc="metrics.csv and checkpoint.pt"/>
  <arg name="resume" default="false" doc="continue from out/checkpoint.pt"/>
  <arg name="evaluate" default="" doc="path of a checkpoint: greedy evaluation instead of training"/>
  <arg name="init_from" default="" doc="path of a checkpoint whose networks training starts from (fresh counters)"/>
  <arg name="reset" default="service" doc="between episodes: service (simulator reset), drive (DWA drive-home) or none"/>
  <arg name="assisted_replay" default="executed" doc="DWA-driven steps in replay: executed, skip or dqn"/>
  <arg name="home" default="" doc="[x, y] (m, map frame) where reset:=drive drives the robot (empty: ~home of params, else [0, 0])"/>
  <arg name="pose_frame" default="" doc="empty: pose from /odom; a frame (map): pose from tf frame -> base_footprint"/>
  <arg name="cmd_vel_topic" default="/cmd_vel" doc="where the agent's command goes (/dql/cmd_vel behind the arbiter)"/>
  <arg name="arbiter_state_topic" default="$(eval '/dwa/state' if arg('cmd_vel_topic') == '/dql/cmd_vel' else '')"/>
  <arg name="required" default="true" doc="shut the launch down when training ends"/>
  <arg name="robotis_topics" default="false" doc="also /get_action and /result as turtlebot3_dqn publishes them (its result_graph.launch)"/>
  <arg name="respawn" default="false" doc="restart the agent if it dies (with resume:=true it continues the run)"/>
  <arg name="goal_source" default="world" doc="world (the simulated world's free space), list (~goals) or map (/map)"/>
  <arg name="params" default="" doc="YAML of further node parameters (config/robot.yaml on a robot)"/>
  <arg name="overrides" default="{}" doc="YAML mapping merged over the config, e.g. {learner: {replay_capacity: 50000}}; method, seed, episodes, world and assisted_replay go over it"/>

  <!-- The node's parameters are tb_dql_agent.ros.config.AgentNodeConfig (an unknown one is fatal, so a namespace
       left from an earlier launch on the same master is cleared). The training is one file, ~config, and one
       mapping merged over it, ~overrides, whose sections are TrainConfig's: the arguments below fill it. -->
  <!-- roslaunch refuses required with respawn: a respawned agent is never required -->
  <node pkg="tb_dql_agent" type="dql_agent_node" name="dql_agent" output="screen" clear_params="true"
        required="$(eval str(arg('required')).lower() == 'true' and str(arg('respawn')).lower() != 'true')"
        respawn="$(arg respawn)" respawn_delay="1">
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <rosparam if="$(eval arg('params') != '')" command="load" file="$(arg params)"/>
    <param name="config" value="$(arg config)"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
    <param name="overrides/run/seed" value="$(arg seed)"/>
    <param name="overrides/run/episodes" value="$(arg episodes)"/>
    <param name="overrides/run/world" value="$(arg world)"/>
    <param name="overrides/exploration/method" value="$(arg method)"/>
    <param name="overrides/learner/assisted_replay" value="$(arg assisted_replay)"/>
    <param name="out" value="$(arg out)"/>
    <param name="resume" value="$(arg resume)"/>
    <param name="evaluate" value="$(arg evaluate)"/>
    <param name="init_from" value="$(arg init_from)"/>
    <param name="reset" value="$(arg reset)"/>
    <rosparam if="$(eval arg('home') != '')" param="home" subst_value="true">$(arg home)</rosparam>
    <param name="pose_frame" value="$(arg pose_frame)"/>
    <param name="arbiter_state_topic" value="$(arg arbiter_state_topic)"/>
    <param name="robotis_topics" value="$(arg robotis_topics)"/>
    <param name="goal_source" value="$(arg goal_source)"/>
    <!-- A respawned agent that finds its run complete must not exit (roslaunch would start it again). -->
    <param name="on_done" value="$(eval 'wait' if str(arg('respawn')).lower() == 'true' else 'exit')"/>
  </node>
</launch>
