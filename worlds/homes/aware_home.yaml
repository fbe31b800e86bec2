# The Aware Home (Georgia Tech) as the paper used it: a living room, a kitchen and a bedroom
# with six skills' worth of devices — a rocker switch, an orange and an ornate toggle light
# switch, a white Ikea drawer with a silver handle and a dark brown drawer with a brass handle.
# Lengths in metres, angles in degrees, colours RGB in [0, 1]; map frame: x east, y north.
name: aware_home
description: A three-room house with five devices (two drawers, three light switches).
bounds: [-0.2, -0.2, 8.2, 6.2]
floor: {texture: wood, color: [0.62, 0.44, 0.27]}
lighting:
  direction: [0.5, -0.35, 1.0]     # daylight through the south-east windows
  ambient: 0.50
  diffuse: 0.22
  color: [1.0, 0.98, 0.95]
  drift_degrees: 4.0
  ambient_drift: 0.012

walls:
  # outer walls (centre lines; 12 cm thick)
  - {from: [0, 0], to: [8, 0], thickness: 0.12, color: [0.90, 0.87, 0.78]}
  - {from: [8, 0], to: [8, 6], thickness: 0.12, color: [0.90, 0.87, 0.78]}
  - {from: [8, 6], to: [0, 6], thickness: 0.12, color: [0.90, 0.87, 0.78]}
  - {from: [0, 6], to: [0, 0], thickness: 0.12, color: [0.90, 0.87, 0.78]}
  # living room | bedroom & kitchen, with a door to each
  - {from: [4, 0], to: [4, 1.0], thickness: 0.10, color: [0.86, 0.89, 0.84]}
  - {from: [4, 2.0], to: [4, 4.0], thickness: 0.10, color: [0.86, 0.89, 0.84]}
  - {from: [4, 5.0], to: [4, 6], thickness: 0.10, color: [0.86, 0.89, 0.84]}
  # bedroom | kitchen
  - {from: [4, 3], to: [8, 3], thickness: 0.10, color: [0.80, 0.85, 0.90]}

rooms:
  - name: living_room
    area: [0, 0, 4, 6]
    light: {position: [2.0, 3.0, 2.4], ambient: 0.17, diffuse: 0.12, color: [1.0, 0.92, 0.78]}
  - name: bedroom
    area: [4, 0, 8, 3]
    light: {position: [6.0, 1.5, 2.4], ambient: 0.17, diffuse: 0.12, color: [1.0, 0.90, 0.75]}
  - name: kitchen
    area: [4, 3, 8, 6]
    light: {position: [6.0, 4.5, 2.4], ambient: 0.17, diffuse: 0.12, color: [0.95, 0.97, 1.0]}

furniture:
  - {name: sofa, kind: sofa, position: [2.4, 5.45], facing: -90, size: [1.8, 0.85, 0.8],
     color: [0.30, 0.38, 0.55], surface: fabric}
  - {name: coffee_table, kind: table, position: [2.4, 4.2], size: [1.0, 0.55, 0.45],
     color: [0.45, 0.30, 0.18], surface: wood}
  - {name: bookshelf, kind: shelf, position: [3.77, 3.0], facing: 180, size: [1.0, 0.36, 1.8],
     color: [0.55, 0.40, 0.25], surface: wood}
  - {name: counter, kind: counter, position: [7.64, 4.35], facing: 180, size: [2.0, 0.6, 0.9],
     color: [0.85, 0.85, 0.82], surface: paint}
  - {name: kitchen_table, kind: table, position: [5.2, 4.3], size: [0.9, 0.8, 0.75],
     color: [0.70, 0.55, 0.35], surface: wood}
  - {name: bed, kind: bed, position: [5.9, 2.0], facing: -90, size: [1.4, 1.9, 0.55],
     color: [0.75, 0.30, 0.30], surface: fabric}
  - {name: nightstand, kind: cabinet, position: [6.9, 2.72], facing: -90, size: [0.45, 0.4, 0.5],
     color: [0.55, 0.40, 0.25], surface: wood}

devices:
  - name: rocker_switch
    kind: rocker
    position: [0.066, 4.6, 1.12]   # on the living room's west wall
    facing: 0
    size: [0.07, 0.115]
    light: living_room
    appearance: {plate_rgb: [0.96, 0.96, 0.94], plate_texture: plastic}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

  - name: dark_brown_drawer
    kind: drawer
    position: [1.6, 0.51, 0.62]    # top drawer of the living room sideboard
    facing: 90
    size: [0.40, 0.16]
    housing: [1.0, 0.75, 0.45]
    appearance: {front_rgb: [0.33, 0.20, 0.11], front_texture: wood, cabinet_rgb: [0.30, 0.18, 0.10],
                 cabinet_texture: wood, handle_rgb: [0.80, 0.62, 0.25], handle_metal: brass}
    safe_zone: {half_extents: [0.25, 0.30, 0.20], offset: [0.2, 0.0, 0.0]}

  - name: white_ikea_drawer
    kind: drawer
    position: [7.49, 1.0, 0.55]    # middle drawer of the bedroom dresser
    facing: 180
    size: [0.46, 0.17]
    housing: [0.8, 0.8, 0.45]
    appearance: {front_rgb: [0.95, 0.95, 0.94], front_texture: paint, cabinet_rgb: [0.93, 0.93, 0.91],
                 cabinet_texture: paint, handle_rgb: [0.80, 0.81, 0.83], handle_metal: brushed_metal}
    safe_zone: {half_extents: [0.25, 0.30, 0.20], offset: [0.2, 0.0, 0.0]}

  - name: orange_switch
    kind: toggle
    position: [6.0, 5.934, 1.15]   # kitchen, north wall
    facing: -90
    size: [0.07, 0.115]
    light: kitchen
    appearance: {plate_rgb: [0.93, 0.45, 0.12], plate_texture: plastic, lever_rgb: [0.97, 0.96, 0.93]}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

  - name: ornate_switch
    kind: toggle
    position: [5.2, 0.066, 1.10]   # bedroom, south wall
    facing: 90
    size: [0.08, 0.125]
    light: bedroom
    appearance: {plate_rgb: [0.86, 0.78, 0.55], plate_texture: ornate, lever_rgb: [0.42, 0.30, 0.12]}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

map: {resolution: 0.05, robot_radius: 0.3}
robot: {start_pose: [2.0, 2.5, 0]}

tour:
  # per device: the skill pair, where the user parked the robot (~0.62 m from the face, facing
  # it), where the user pointed, and 8 practice poses in the room, each >= 0.5 m from the device
  - device: rocker_switch
    skills: [rocker.on, rocker.off]
    parking_pose: [0.686, 4.600, 180]
    hint: [0.076, 4.585, 1.145]
    practice_poses:
      - [3.62, 0.38, 130]
      - [0.38, 1.13, 95]
      - [3.62, 5.62, -164]
      - [2.98, 3.02, 152]
      - [1.13, 2.77, 120]
      - [2.12, 1.33, 122]
      - [3.67, 1.82, 142]
      - [3.67, 4.22, 174]
  - device: dark_brown_drawer
    skills: [drawer.open, drawer.close]
    parking_pose: [1.600, 1.130, -90]
    hint: [1.565, 0.540, 0.600]
    practice_poses:
      - [3.62, 5.62, -112]
      - [0.38, 4.38, -72]
      - [3.27, 3.08, -123]
      - [3.62, 0.38, 176]
      - [0.38, 2.52, -59]
      - [1.73, 3.52, -92]
      - [1.18, 5.62, -85]
      - [0.38, 0.38, 6]
  - device: white_ikea_drawer
    skills: [drawer.open, drawer.close]
    parking_pose: [6.870, 1.000, 0]
    hint: [7.460, 0.965, 0.530]
    practice_poses:
      - [4.38, 2.62, -28]
      - [4.67, 0.38, 13]
      - [7.62, 2.62, -95]
      - [4.88, 1.53, -11]
      - [5.88, 0.38, 21]
      - [6.92, 1.98, -60]
      - [7.62, 1.73, -101]
      - [7.28, 0.38, 71]
  - device: orange_switch
    skills: [light_switch.up, light_switch.down]
    parking_pose: [6.000, 5.314, 90]
    hint: [6.018, 5.924, 1.170]
    practice_poses:
      - [4.38, 3.38, 58]
      - [7.03, 3.38, 112]
      - [4.38, 5.03, 29]
      - [7.33, 5.62, 167]
      - [5.73, 3.52, 83]
      - [6.98, 4.53, 125]
      - [6.08, 4.38, 93]
      - [5.12, 5.62, 19]
  - device: ornate_switch
    skills: [light_switch.up, light_switch.down]
    parking_pose: [5.200, 0.686, -90]
    hint: [5.182, 0.076, 1.120]
    practice_poses:
      - [7.62, 2.62, -133]
      - [7.33, 0.38, -172]
      - [4.38, 2.62, -72]
      - [6.92, 1.58, -139]
      - [4.38, 1.48, -60]
      - [6.23, 0.38, -163]
      - [4.38, 0.38, -21]
      - [7.62, 1.82, -144]
