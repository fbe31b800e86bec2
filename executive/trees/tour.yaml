# yaml-language-server: $schema=../task-tree.schema.json
description: >
  The home tour (initialization) of aware_home: for every device, store it, fit the PCA basis on
  the first capture and run its skill pair until each skill has a success and a failure.
tree:
  sequence:
    name: home tour
    memory: true
    children:
      - tour: {device: rocker_switch}
      - tour: {device: dark_brown_drawer}
      - tour: {device: white_ikea_drawer}
      - tour: {device: orange_switch}
      - tour: {device: ornate_switch}
