# expect-line: 6
tree:
  sequence:
    memory: true
    children:
      - operatee: {device: orange_switch, skill: light_switch.down}
