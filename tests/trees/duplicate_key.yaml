# expect-line: 5
tree:
  operate:
    device: orange_switch
    device: ornate_switch
    skill: light_switch.down
