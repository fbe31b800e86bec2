# expect-line: 3
tree:
  operate: {device: orange_swich, skill: light_switch.down}
