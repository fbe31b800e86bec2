# expect-line: 6
tree:
  sequence:
    memory: true
    children:
      - operate: {device: orange_switch, skill: light_switch.down}
        retry: {tries: 2}
