# yaml-language-server: $schema=../task-tree.schema.json
description: >
  Operate one device with retry: drive to it, perceive, act at the mode of the points predicted
  to succeed; after a failure learn from it and choose again from the same capture.
tree:
  operate: {device: orange_switch, skill: light_switch.down, tries: 3}
