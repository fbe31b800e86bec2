# expect-line: 5
tree:
  operate:
    device: orange_switch
    tries: three
    skill: light_switch.down
