# expect-line: 3
tree:
  training: {devce: orange_switch}
