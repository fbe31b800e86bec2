# expect-line: 3
tree:
  operate: {device: orange_switch, skill: light_switch.down, strategy: best}
