# expect-line: 3
tree:
  sequence:
    children:
      - operate: {device: orange_switch, skill: light_switch.down}
