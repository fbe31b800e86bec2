# expect-line: 3
tree:
  operate: {device: white_ikea_drawer, skill: light_switch.down}
