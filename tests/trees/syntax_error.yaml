# expect-line: 4
tree:
  operate: {device: orange_switch, skill: light_switch.down
  other: [1, 2
