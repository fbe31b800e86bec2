# yaml-language-server: $schema=../task-tree.schema.json
description: Close both drawers of aware_home (included by evening_routine.yaml).
tree:
  sequence:
    memory: true
    children:
      - force_success:
          child:
            operate: {device: white_ikea_drawer, skill: drawer.close, tries: 3}
      - operate: {device: dark_brown_drawer, skill: drawer.close, tries: 3}
