<launch>
  <!-- A real TurtleBot3 Burger running ROBOTIS's bringup (/scan, /odom, /cmd_vel, tf odom -> base_footprint):
       SLAM (or a saved map + localization), the DWA arbiter and the DQL agent; no simulator service is used. -->
  <arg name="map" default="" doc="saved map YAML: localize on it; empty: build the map live with SLAM"/>
  <arg name="initial_pose" default="[0.0, 0.0, 0.0]" doc="with map: the robot's start [x, y, yaw] in the map frame"/>
  <arg name="particles" default="" doc="SLAM particles (empty: config/slam.yaml)"/>
  <arg name="method" default="dynamic" doc="exploration: static, scenario or dynamic"/>
  <arg name="seed" default="0"/>
  <arg name="episodes" default="77" doc="the paper's physical run: 77 episodes"/>
  <arg name="config" default="$(find tb_dql_agent)/config/train.yaml"/>
  <arg name="params" default="$(find tb_dql_agent)/config/robot.yaml" doc="agent node parameters: goals, home, reset"/>
  <arg name="out" default="$(env HOME)/tb_dql_runs/robot_$(arg method)_s$(arg seed)" doc="metrics, checkpoints"/>
  <arg name="resume" default="false" doc="continue from out/checkpoint.pt (after a battery change)"/>
  <arg name="evaluate" default="" doc="path of a checkpoint (e.g. trained in simulation): greedy, no learning"/>
  <arg name="init_from" default="" doc="path of a checkpoint (e.g. from simulation) to train on from"/>
  <arg name="goal_source" default="map" doc="map (free space of /map) or list (goals in params)"/>
  <arg name="assist" default="true" doc="false: DQL alone (the arbiter only drives home between episodes)"/>
  <arg name="takeover_distance" default="0.17" doc="m: the DWA drives when the closest obstacle is this close"/>
  <arg name="takeover_lookahead" default="0.0" doc="s: the takeover also on where the DQN's command leads (0: paper)"/>
  <arg name="overrides" default="{}" doc="YAML mapping merged over the config, e.g. {task: {max_steps: 300}}"/>
  <arg name="record" default="false" doc="record a bag of scan, odom, commands, arbiter state, goal, metrics, map, tf"/>
  <arg name="view" default="false" doc="write a live PNG view to OUT/view/live.png every view_period wall s"/>
  <arg name="view_period" default="2.0"/>
  <arg name="bag" default="$(arg out)/run.bag"/>
  <arg name="bag_lz4" default="false" doc="record: LZ4-compressed chunks"/>
  <arg name="bag_split_size" default="0" doc="record: MB per file (BAG_0.bag, ...; read back as BAG); 0: one file"/>
  <arg name="bag_split_duration" default="" doc="record: time per file (e.g. 10m) instead of bag_split_size"/>
  <arg name="respawn" default="false"
       doc="restart SLAM, the arbiter and the agent if one dies; the agent then resumes its run from out (docs/reliability.md)"/>
  <arg name="use_sim_time" default="false" doc="true only when the bringup is a simulator or a bag with /clock"/>
  <arg name="static_tf" default="true"
       doc="publish the Burger's base_footprint -> base_link -> base_scan (the URDF's offsets); false when the robot already runs robot_state_publisher"/>

  <param if="$(arg use_sim_time)" name="/use_sim_time" value="true"/>
  <node if="$(arg static_tf)" pkg="tb_bringup" type="burger_tf" name="burger_tf" output="screen"/>
  <group if="$(eval arg('map') == '')">
    <include file="$(find tb_slam)/launch/slam.launch">
      <arg name="particles" value="$(arg particles)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="respawn" value="$(arg respawn)"/>
    </include>
  </group>
  <group unless="$(eval arg('map') == '')">
    <include file="$(find tb_slam)/launch/map_server.launch">
      <arg name="map" value="$(arg map)"/>
    </include>
    <include file="$(find tb_slam)/launch/slam.launch">
      <arg name="mode" value="localization"/>
      <arg name="initial_pose" value="$(arg initial_pose)"/>
      <arg name="particles" value="$(arg particles)"/>
      <arg name="seed" value="$(arg seed)"/>
      <arg name="respawn" value="$(arg respawn)"/>
    </include>
  </group>
  <include file="$(find tb_dwa_assist)/launch/arbiter.launch">
    <arg name="takeover_distance" value="$(eval arg('takeover_distance') if str(arg('assist')).lower() == 'true' else 0.0)"/>
    <arg name="takeover_lookahead" value="$(arg takeover_lookahead)"/>
    <arg name="sync_to_clock" value="false"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
  <include file="$(find tb_dql_agent)/launch/agent.launch">
    <arg name="method" value="$(arg method)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="params" value="$(arg params)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="resume" value="$(eval str(arg('resume')).lower() == 'true' or str(arg('respawn')).lower() == 'true')"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="evaluate" value="$(arg evaluate)"/>
    <arg name="init_from" value="$(arg init_from)"/>
    <arg name="reset" value="drive"/>
    <arg name="pose_frame" value="map"/>
    <arg name="goal_source" value="$(arg goal_source)"/>
    <arg name="cmd_vel_topic" value="/dql/cmd_vel"/>
    <arg name="required" value="false"/>
    <arg name="overrides" value="$(arg overrides)"/>
  </include>
  <include if="$(arg view)" file="$(find tb_bringup)/launch/live_view.launch">
    <arg name="out" value="$(arg out)/view"/>
    <arg name="period" value="$(arg view_period)"/>
    <arg name="world" value=""/>
    <arg name="pose_frame" value="map"/>
  </include>
  <include if="$(arg record)" file="$(find tb_bringup)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="lz4" value="$(arg bag_lz4)"/>
    <arg name="split_size" value="$(arg bag_split_size)"/>
    <arg name="split_duration" value="$(arg bag_split_duration)"/>
  </include>
</launch>
