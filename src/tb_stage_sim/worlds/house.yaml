# A 5 x 4 m flat of four rooms joined by 0.7-0.9 m doorways, with furniture: a living room (spawn), a kitchen, a
# bedroom and a study. Interior walls are 0.05 m boxes as in maze_physical; sizes follow ordinary furniture (a
# two-seat sofa, a 0.8 m table, a 1.4 m bed). Written to test what was tuned on maze_physical elsewhere
# (docs/worlds.md).
name: house
description: A 5 x 4 m flat, four rooms, doorways of 0.7-0.9 m, furniture (20 m^2).
bounds: [0.0, 0.0, 5.0, 4.0]
walls:
  - [0.0, 0.0, 5.0, 0.0]
  - [5.0, 0.0, 5.0, 4.0]
  - [5.0, 4.0, 0.0, 4.0]
  - [0.0, 4.0, 0.0, 0.0]
boxes:
  # the wall between the living room / kitchen and the bedroom / study (y = 2.2): doors x 1.0-1.8 and 3.6-4.3
  - {name: wall_mid_west, center: [0.5, 2.2], size: [1.0, 0.05]}
  - {name: wall_mid_centre, center: [2.7, 2.2], size: [1.8, 0.05]}
  - {name: wall_mid_east, center: [4.65, 2.2], size: [0.7, 0.05]}
  # living room | kitchen (x = 3.0): door y 0.7-1.6
  - {name: wall_kitchen_south, center: [3.0, 0.35], size: [0.05, 0.7]}
  - {name: wall_kitchen_north, center: [3.0, 1.9], size: [0.05, 0.6]}
  # bedroom | study (x = 2.5): door y 2.9-3.6
  - {name: wall_bedroom_south, center: [2.5, 2.55], size: [0.05, 0.7]}
  - {name: wall_bedroom_north, center: [2.5, 3.8], size: [0.05, 0.4]}
  # furniture
  - {name: sofa, center: [1.2, 0.3], size: [1.4, 0.5]}
  - {name: kitchen_counter, center: [4.7, 1.0], size: [0.5, 1.4]}
  - {name: bed, center: [0.75, 3.35], size: [1.4, 1.1]}
  - {name: desk, center: [4.2, 3.75], size: [1.0, 0.45]}
  - {name: wardrobe, center: [2.1, 3.75], size: [0.6, 0.4]}
circles:
  - {name: table, center: [2.0, 1.35], radius: 0.4}
  - {name: kitchen_stool, center: [3.7, 0.45], radius: 0.18}
  - {name: study_chair, center: [3.4, 3.2], radius: 0.22}
spawn: [0.5, 1.2, 0.0]
goals:
  region: [0.0, 0.0, 5.0, 4.0]
  clearance: 0.25
