# dql_agent node parameters on a real TurtleBot3 (robot.launch): nothing here needs a simulator service. Every key is
# a field of tb_dql_agent.ros.config.AgentNodeConfig (defaults and checks there).
reset_service: ""          # no teleport: the DWA's drive-home action is the only reset
collision_topic: ""        # no contact sensor: a collision is the closest scan return < task.collision_distance
set_goal_service: ""       # goals go out on /goal only
goal_map: /map             # goal_source map: goals on this map's known free space
goal_clearance: 0.3        # m from any occupied or unknown cell
robot_radius: 0.105        # m: the Burger's footprint, for which free cells the robot can reach from home
home: [0.0, 0.0]           # map frame: where drive-home takes the robot (GMapping's map origin is the start pose)
map_timeout: 60.0          # s to wait for the first map
# goal_source list: measured spots on the floor, in the map frame
goals: [[1.5, 0.0], [0.3, 1.5], [1.6, 1.0], [2.7, 0.1], [2.7, 1.9]]
