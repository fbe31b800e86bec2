# expect-line: 2
trees:
  operate: {device: orange_switch, skill: light_switch.down}
