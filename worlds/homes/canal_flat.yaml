# A third home that is not one of the paper's sites: a four-room ground-floor flat (living
# room, study, kitchen, bedroom) with six devices, two of each kind, so that every device has a
# sibling of its kind (leave-one-device-out priors). Its appearances, sizes and lighting differ
# from hrl_lab and aware_home: a slate metal and a mint rocker, a black and a brass toggle with
# bigger and smaller plates, a light oak drawer with a long black handle in a white kitchen
# carcass and a low sage drawer with a short brass handle; carpet, cool daylight from the
# north-west, room lights of other strengths and colours.
#
# HELD OUT: this file was written and frozen before the learning method was tuned. It exists
# for an honest held-out measurement; do not change it to make results better.
# Lengths in metres, angles in degrees, colours RGB in [0, 1]; map frame: x east, y north.
name: canal_flat
description: A four-room flat with six devices (two rockers, two toggles, two drawers); held out from tuning.
bounds: [-0.2, -0.2, 7.2, 6.2]
floor: {texture: carpet, color: [0.46, 0.48, 0.52]}
lighting:
  direction: [-0.35, 0.6, 1.0]     # daylight through the north-west windows
  ambient: 0.46
  diffuse: 0.26
  color: [0.95, 0.97, 1.0]
  drift_degrees: 5.0
  ambient_drift: 0.015

walls:
  # outer walls (centre lines; 14 cm thick)
  - {from: [0, 0], to: [7, 0], thickness: 0.14, color: [0.82, 0.79, 0.74]}
  - {from: [7, 0], to: [7, 6], thickness: 0.14, color: [0.82, 0.79, 0.74]}
  - {from: [7, 6], to: [0, 6], thickness: 0.14, color: [0.82, 0.79, 0.74]}
  - {from: [0, 6], to: [0, 0], thickness: 0.14, color: [0.82, 0.79, 0.74]}
  # west half | east half: a door living room -> bedroom, a door study -> kitchen
  - {from: [3.5, 0], to: [3.5, 1.2], thickness: 0.10, color: [0.72, 0.79, 0.86]}
  - {from: [3.5, 2.2], to: [3.5, 4.4], thickness: 0.10, color: [0.72, 0.79, 0.86]}
  - {from: [3.5, 5.4], to: [3.5, 6], thickness: 0.10, color: [0.72, 0.79, 0.86]}
  # living room | study, with a door
  - {from: [0, 3.4], to: [2.0, 3.4], thickness: 0.10, color: [0.84, 0.80, 0.88]}
  - {from: [3.0, 3.4], to: [3.5, 3.4], thickness: 0.10, color: [0.84, 0.80, 0.88]}
  # bedroom | kitchen
  - {from: [3.5, 3.0], to: [7, 3.0], thickness: 0.10, color: [0.92, 0.86, 0.70]}

rooms:
  - name: living_room
    area: [0, 0, 3.5, 3.4]
    light: {position: [1.75, 1.7, 2.3], ambient: 0.15, diffuse: 0.14, color: [1.0, 0.86, 0.68]}
  - name: study
    area: [0, 3.4, 3.5, 6]
    light: {position: [1.75, 4.7, 2.3], ambient: 0.19, diffuse: 0.10, color: [0.92, 0.96, 1.0]}
  - name: kitchen
    area: [3.5, 3.0, 7, 6]
    light: {position: [5.2, 4.5, 2.4], ambient: 0.16, diffuse: 0.13, color: [1.0, 1.0, 0.94]}
  - name: bedroom
    area: [3.5, 0, 7, 3.0]
    light: {position: [5.2, 1.5, 2.3], ambient: 0.14, diffuse: 0.12, color: [1.0, 0.82, 0.62]}

furniture:
  - {name: sofa, kind: sofa, position: [2.0, 0.52], facing: 90, size: [1.9, 0.85, 0.8],
     color: [0.62, 0.30, 0.22], surface: fabric}
  - {name: coffee_table, kind: table, position: [2.0, 1.55], facing: 90, size: [1.0, 0.5, 0.42],
     color: [0.20, 0.20, 0.22], surface: metal}
  - {name: tv_cabinet, kind: cabinet, position: [1.0, 3.12], facing: -90, size: [1.2, 0.45, 0.5],
     color: [0.15, 0.15, 0.16], surface: plastic}
  - {name: desk, kind: table, position: [0.45, 4.4], facing: 0, size: [1.2, 0.7, 0.74],
     color: [0.85, 0.84, 0.80], surface: paint}
  - {name: study_shelf, kind: shelf, position: [2.7, 5.74], facing: -90, size: [1.0, 0.36, 1.9],
     color: [0.80, 0.80, 0.78], surface: paint}
  - {name: counter, kind: counter, position: [6.63, 4.3], facing: 180, size: [2.0, 0.6, 0.9],
     color: [0.28, 0.42, 0.40], surface: paint}
  - {name: fridge, kind: box, position: [6.6, 5.6], facing: 180, size: [0.6, 0.6, 1.8],
     color: [0.88, 0.89, 0.90], surface: metal}
  - {name: kitchen_table, kind: table, position: [4.9, 4.25], facing: 90, size: [0.8, 0.7, 0.75],
     color: [0.60, 0.47, 0.30], surface: wood}
  - {name: bed, kind: bed, position: [4.9, 2.0], facing: -90, size: [1.0, 1.9, 0.5],
     color: [0.30, 0.45, 0.62], surface: fabric}
  - {name: nightstand, kind: cabinet, position: [5.7, 2.72], facing: -90, size: [0.4, 0.4, 0.5],
     color: [0.85, 0.84, 0.80], surface: paint}

devices:
  - name: slate_rocker
    kind: rocker
    position: [0.076, 1.6, 1.18]   # living room, west wall
    facing: 0
    size: [0.082, 0.128]
    light: living_room
    appearance: {plate_rgb: [0.30, 0.32, 0.36], plate_texture: brushed_metal,
                 bezel_rgb: [0.22, 0.23, 0.25], paddle_rgb: [0.88, 0.88, 0.86]}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

  - name: mint_rocker
    kind: rocker
    position: [1.2, 5.924, 1.05]   # study, north wall
    facing: -90
    size: [0.075, 0.12]
    light: study
    appearance: {plate_rgb: [0.60, 0.79, 0.70], plate_texture: paint,
                 bezel_rgb: [0.52, 0.70, 0.62], paddle_rgb: [0.97, 0.97, 0.94]}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

  - name: brass_toggle
    kind: toggle
    position: [3.556, 3.7, 1.12]   # kitchen, west wall
    facing: 0
    size: [0.065, 0.105]
    light: kitchen
    appearance: {plate_rgb: [0.80, 0.62, 0.28], plate_texture: brass, lever_rgb: [0.30, 0.20, 0.10]}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

  - name: black_toggle
    kind: toggle
    position: [6.924, 1.8, 1.22]   # bedroom, east wall
    facing: 180
    size: [0.09, 0.14]
    light: bedroom
    appearance: {plate_rgb: [0.13, 0.13, 0.14], plate_texture: plastic, lever_rgb: [0.78, 0.78, 0.75]}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

  - name: oak_drawer
    kind: drawer
    position: [5.6, 5.48, 0.78]    # top drawer of the kitchen's base cabinet, north wall
    facing: -90
    size: [0.52, 0.14]
    housing: [0.9, 0.9, 0.45]
    appearance: {front_rgb: [0.72, 0.55, 0.34], front_texture: wood, cabinet_rgb: [0.90, 0.88, 0.84],
                 cabinet_texture: paint, handle_rgb: [0.12, 0.12, 0.13], handle_metal: brushed_metal}
    mechanics: {handle_length: 0.16}
    safe_zone: {half_extents: [0.25, 0.30, 0.20], offset: [0.2, 0.0, 0.0]}

  - name: sage_drawer
    kind: drawer
    position: [6.2, 0.52, 0.46]    # a low chest in the bedroom, south wall
    facing: 90
    size: [0.36, 0.20]
    housing: [0.7, 0.62, 0.45]
    appearance: {front_rgb: [0.56, 0.66, 0.52], front_texture: paint, cabinet_rgb: [0.50, 0.60, 0.47],
                 cabinet_texture: paint, handle_rgb: [0.86, 0.70, 0.32], handle_metal: brass}
    mechanics: {handle_length: 0.10}
    safe_zone: {half_extents: [0.25, 0.30, 0.20], offset: [0.2, 0.0, 0.0]}

map: {resolution: 0.05, robot_radius: 0.3}
robot: {start_pose: [2.4, 2.6, -90]}

tour:
  # per device: the skill pair, where the user parked the robot (~0.62 m from the face, facing
  # it), where the user pointed, and 8 practice poses in the room, each >= 0.5 m from the device
  - device: slate_rocker
    skills: [rocker.on, rocker.off]
    parking_pose: [0.696, 1.600, 180]
    hint: [0.086, 1.622, 1.196]
    practice_poses:
      - [0.45, 0.45, 70]
      - [3.08, 1.30, 175]
      - [1.00, 2.30, -130]
      - [2.00, 2.40, -160]
      - [2.90, 2.90, -150]
      - [0.50, 1.00, 100]
      - [2.85, 2.15, -170]
      - [0.45, 2.50, -75]
  - device: mint_rocker
    skills: [rocker.on, rocker.off]
    parking_pose: [1.200, 5.304, 90]
    hint: [1.183, 5.914, 1.077]
    practice_poses:
      - [0.45, 5.55, -20]
      - [1.30, 4.30, 95]
      - [2.00, 3.85, 120]
      - [3.05, 4.00, 150]
      - [2.50, 5.00, 160]
      - [3.05, 5.10, -170]
      - [1.70, 5.45, 110]
      - [1.95, 4.70, 125]
  - device: brass_toggle
    skills: [light_switch.up, light_switch.down]
    parking_pose: [4.176, 3.700, 180]
    hint: [3.566, 3.721, 1.103]
    practice_poses:
      - [4.30, 3.40, 170]
      - [5.90, 3.40, 175]
      - [5.95, 4.50, -160]
      - [3.90, 4.30, -110]
      - [4.50, 5.55, -120]
      - [5.00, 5.00, -140]
      - [3.95, 5.50, -95]
      - [5.50, 3.45, 180]
  - device: black_toggle
    skills: [light_switch.up, light_switch.down]
    parking_pose: [6.304, 1.800, 0]
    hint: [6.914, 1.787, 1.239]
    practice_poses:
      - [4.00, 0.45, 20]
      - [3.95, 2.55, -10]
      - [5.00, 0.55, 30]
      - [5.90, 1.60, 10]
      - [6.50, 2.55, -60]
      - [6.20, 2.15, -30]
      - [5.45, 0.50, 40]
      - [6.55, 1.05, 60]
  - device: oak_drawer
    skills: [drawer.open, drawer.close]
    parking_pose: [5.600, 4.860, 90]
    hint: [5.642, 5.452, 0.765]
    practice_poses:
      - [4.32, 3.42, 60]
      - [5.88, 3.42, 95]
      - [5.95, 4.52, 110]
      - [3.92, 4.32, 30]
      - [4.52, 5.52, -10]
      - [5.02, 4.98, 45]
      - [3.97, 5.45, 0]
      - [5.95, 4.95, 140]
  - device: sage_drawer
    skills: [drawer.open, drawer.close]
    parking_pose: [6.200, 1.140, -90]
    hint: [6.168, 0.549, 0.478]
    practice_poses:
      - [4.05, 0.48, 0]
      - [3.95, 2.50, -30]
      - [5.02, 0.57, -5]
      - [5.88, 1.62, -80]
      - [6.48, 2.52, -95]
      - [6.22, 2.12, -90]
      - [5.80, 1.00, -60]
      - [6.55, 1.08, -120]
