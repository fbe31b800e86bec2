# expect-line: 2
tree:
