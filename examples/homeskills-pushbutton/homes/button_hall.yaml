# A hallway with a two-button push-button light switch beside the door (ON above, OFF below):
# the home file that shows the homeskills-pushbutton device kind in use. Lengths in metres,
# angles in degrees, colours RGB in [0, 1].
name: button_hall
description: A hallway with a bench, a shoe shelf and a push-button switch for the ceiling light.
bounds: [-0.2, -0.2, 5.2, 4.2]
floor: {texture: tiles, color: [0.70, 0.68, 0.62]}
lighting:
  direction: [0.3, -0.5, 1.0]
  ambient: 0.50
  diffuse: 0.22
  drift_degrees: 4.0
  ambient_drift: 0.012

walls:
  - {from: [0, 0], to: [5, 0], thickness: 0.12, color: [0.88, 0.86, 0.80]}
  - {from: [5, 0], to: [5, 4], thickness: 0.12, color: [0.88, 0.86, 0.80]}
  - {from: [5, 4], to: [0, 4], thickness: 0.12, color: [0.80, 0.86, 0.84]}
  - {from: [0, 4], to: [0, 0], thickness: 0.12, color: [0.88, 0.86, 0.80]}

rooms:
  - name: hall
    area: [0, 0, 5, 4]
    light: {position: [2.5, 2.0, 2.5], ambient: 0.17, diffuse: 0.12, color: [1.0, 0.95, 0.85]}

furniture:
  - {name: bench, kind: counter, position: [2.5, 0.36], facing: 90, size: [1.6, 0.6, 0.45],
     color: [0.50, 0.36, 0.22], surface: wood}
  - {name: shoe_shelf, kind: shelf, position: [4.78, 2.2], facing: 180, size: [1.0, 0.36, 1.2],
     color: [0.62, 0.62, 0.60], surface: paint}

devices:
  - name: hall_button
    kind: push_button
    position: [1.8, 3.934, 1.15]   # north wall, beside the door
    facing: -90
    size: [0.08, 0.12]
    light: hall
    appearance: {plate_rgb: [0.93, 0.92, 0.88], plate_texture: brass, on_rgb: [0.95, 0.93, 0.86],
                 off_rgb: [0.10, 0.10, 0.11]}
    safe_zone: {half_extents: [0.08, 0.12, 0.14]}

map: {resolution: 0.05, robot_radius: 0.3}
robot: {start_pose: [2.5, 2.0, 90]}

tour:
  - device: hall_button          # skills default to the kind's pair: push_button.on / .off
    parking_pose: [1.800, 3.314, 90]
    hint: [1.812, 3.924, 1.158]     # where the user pointed: the plate, between the buttons
    practice_poses:
      - [0.45, 0.45, 65]
      - [4.40, 0.95, 125]
      - [0.50, 2.40, 45]
      - [3.60, 3.50, 170]
      - [2.90, 1.60, 110]
      - [1.00, 1.50, 70]
      - [3.90, 2.40, 145]
      - [0.45, 3.50, 5]
