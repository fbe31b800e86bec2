# expect-line: 1
