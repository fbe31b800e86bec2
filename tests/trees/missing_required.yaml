# expect-line: 3
tree:
  operate: {device: orange_switch}
