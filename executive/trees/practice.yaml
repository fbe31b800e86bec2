# yaml-language-server: $schema=../task-tree.schema.json
description: >
  Autonomous practice for every device of aware_home: visit the practice poses that have not
  converged, round-robin, until all have (at most 60 visits per device; run again to continue).
tree:
  sequence:
    name: practice
    memory: true
    children:
      - training: {device: rocker_switch, max_visits: 60}
      - training: {device: dark_brown_drawer, max_visits: 60}
      - training: {device: white_ikea_drawer, max_visits: 60}
      - training: {device: orange_switch, max_visits: 60}
      - training: {device: ornate_switch, max_visits: 60}
