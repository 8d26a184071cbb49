# Paper §4.1: the empty 4 x 4 m (16 m^2) training arena, reset pose at its centre (0, 0) facing +x.
name: arena_4x4
description: Empty 4 x 4 m arena walled on four sides (paper section 4.1, ROBOTIS stage 1 without obstacles).
bounds: [-2.0, -2.0, 2.0, 2.0]
walls:
  - [-2.0, -2.0, 2.0, -2.0]
  - [2.0, -2.0, 2.0, 2.0]
  - [2.0, 2.0, -2.0, 2.0]
  - [-2.0, 2.0, -2.0, -2.0]
spawn: [0.0, 0.0, 0.0]
goals:
  region: [-1.7, -1.7, 1.7, 1.7]
  clearance: 0.3
