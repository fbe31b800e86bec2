# expect-line: 3
tree:
  retry: {tries: 2}
