# expect-line: 5
tree:
  sequence:
    memory: true
    children: {operate: {device: orange_switch, skill: light_switch.down}}
