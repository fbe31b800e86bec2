# The Healthcare Robotics Lab (Georgia Tech) site of the paper: one room with one rocker switch
# that controls the room's ceiling light. Lengths in metres, angles in degrees, colours RGB.
name: hrl_lab
description: A lab room with lab benches, a desk and one rocker light switch.
bounds: [-0.2, -0.2, 6.2, 5.2]
floor: {texture: tiles, color: [0.80, 0.80, 0.76]}
lighting:
  direction: [-0.4, -0.5, 1.0]
  ambient: 0.50
  diffuse: 0.22
  drift_degrees: 4.0
  ambient_drift: 0.012

walls:
  - {from: [0, 0], to: [6, 0], thickness: 0.12, color: [0.86, 0.86, 0.80]}
  - {from: [6, 0], to: [6, 5], thickness: 0.12, color: [0.86, 0.86, 0.80]}
  - {from: [6, 5], to: [0, 5], thickness: 0.12, color: [0.78, 0.84, 0.88]}
  - {from: [0, 5], to: [0, 0], thickness: 0.12, color: [0.86, 0.86, 0.80]}

rooms:
  - name: lab
    area: [0, 0, 6, 5]
    light: {position: [3.0, 2.5, 2.6], ambient: 0.17, diffuse: 0.12, color: [0.97, 0.97, 1.0]}

furniture:
  - {name: bench_west, kind: counter, position: [0.41, 2.0], facing: 0, size: [2.4, 0.7, 0.9],
     color: [0.35, 0.35, 0.38], surface: plastic}
  - {name: bench_south, kind: counter, position: [3.6, 0.41], facing: 90, size: [2.4, 0.7, 0.9],
     color: [0.35, 0.35, 0.38], surface: plastic}
  - {name: desk, kind: table, position: [4.8, 3.4], size: [1.4, 0.7, 0.74],
     color: [0.70, 0.58, 0.40], surface: wood}
  - {name: shelf, kind: shelf, position: [5.76, 1.6], facing: 180, size: [1.2, 0.4, 1.9],
     color: [0.55, 0.55, 0.58], surface: metal}

devices:
  - name: rocker_switch
    kind: rocker
    position: [2.2, 4.934, 1.12]   # north wall, beside the door
    facing: -90
    size: [0.07, 0.115]
    light: lab
    appearance: {plate_rgb: [0.94, 0.93, 0.88], plate_texture: plastic}
    safe_zone: {half_extents: [0.08, 0.15, 0.15]}

map: {resolution: 0.05, robot_radius: 0.3}
robot: {start_pose: [2.5, 2.5, 90]}

tour:
  - device: rocker_switch
    skills: [rocker.on, rocker.off]
    parking_pose: [2.200, 4.314, 90]
    hint: [2.185, 4.924, 1.145]
    practice_poses:
      - [5.62, 0.38, 127]
      - [0.38, 0.38, 68]
      - [5.62, 4.62, 175]
      - [3.02, 1.58, 104]
      - [5.33, 2.48, 142]
      - [1.08, 2.42, 66]
      - [3.97, 3.77, 147]
      - [0.38, 4.58, 11]
