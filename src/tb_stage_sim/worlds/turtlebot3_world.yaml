# After ROBOTIS's turtlebot3_world (turtlebot3_gazebo/models/turtlebot3_world/model.sdf): a 3 x 3 grid of pillars,
# radius 0.15 m, 1.1 m apart, centred on the origin, inside a hexagonal wall; the robot spawns at (-2.0, -0.5) as
# turtlebot3_world.launch places it. The wall there is a mesh (wall.dae, scaled 0.25) with no dimensions in the SDF:
# here a regular hexagon, vertices 2.6 m from the centre on the x axis (apothem 2.25 m), so the spawn is 0.27 m
# from it as in Gazebo's (docs/worlds.md).
name: turtlebot3_world
description: ROBOTIS's turtlebot3_world layout (9 pillars in a hexagonal arena, about 17.6 m^2).
bounds: [-2.6, -2.252, 2.6, 2.252]
walls:
  - [2.6, 0.0, 1.3, 2.2517]
  - [1.3, 2.2517, -1.3, 2.2517]
  - [-1.3, 2.2517, -2.6, 0.0]
  - [-2.6, 0.0, -1.3, -2.2517]
  - [-1.3, -2.2517, 1.3, -2.2517]
  - [1.3, -2.2517, 2.6, 0.0]
circles:
  - {name: pillar_1_1, center: [-1.1, -1.1], radius: 0.15}
  - {name: pillar_1_2, center: [-1.1, 0.0], radius: 0.15}
  - {name: pillar_1_3, center: [-1.1, 1.1], radius: 0.15}
  - {name: pillar_2_1, center: [0.0, -1.1], radius: 0.15}
  - {name: pillar_2_2, center: [0.0, 0.0], radius: 0.15}
  - {name: pillar_2_3, center: [0.0, 1.1], radius: 0.15}
  - {name: pillar_3_1, center: [1.1, -1.1], radius: 0.15}
  - {name: pillar_3_2, center: [1.1, 0.0], radius: 0.15}
  - {name: pillar_3_3, center: [1.1, 1.1], radius: 0.15}
spawn: [-2.0, -0.5, 0.0]
goals:
  # the rectangle inside the hexagon's flat sides; the clearance keeps goals off the slanted walls near its corners
  region: [-1.6, -1.95, 1.6, 1.95]
  clearance: 0.3
