# Paper §5.1, Fig. 5: the 3.75 x 2.75 m physical maze with 2 interior walls, a static robot and a router walled by
# 3 boxes. Coordinates are chosen to match the photo's layout (docs/worlds.md); the reset pose (0, 0) is the
# lower-left corner area, facing +x, as GMapping's map origin sits where the robot starts.
name: maze_physical
description: Physical maze of paper Fig. 5 (3.75 x 2.75 m, about 10.31 m^2).
bounds: [-0.5, -0.5, 3.25, 2.25]
walls:
  - [-0.5, -0.5, 3.25, -0.5]
  - [3.25, -0.5, 3.25, 2.25]
  - [3.25, 2.25, -0.5, 2.25]
  - [-0.5, 2.25, -0.5, -0.5]
boxes:
  - {name: wall_a, center: [1.0, 0.35], size: [0.05, 1.7]}      # from the bottom wall, leaves a 1.05 m gap at the top
  - {name: wall_b, center: [2.2, 1.425], size: [0.05, 1.65]}    # from the top wall, leaves a 1.1 m gap at the bottom
  - {name: router, center: [3.15, 0.9], size: [0.15, 0.25]}
  - {name: router_box_left, center: [2.9, 0.9], size: [0.1, 0.6]}
  - {name: router_box_top, center: [3.1, 1.25], size: [0.3, 0.1]}
  - {name: router_box_bottom, center: [3.1, 0.55], size: [0.3, 0.1]}
circles:
  - {name: static_robot, center: [1.6, 1.75], radius: 0.105}   # a parked TurtleBot3 Burger
spawn: [0.0, 0.0, 0.0]
goals:
  region: [-0.5, -0.5, 3.25, 2.25]
  clearance: 0.25
