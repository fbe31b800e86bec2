# expect-line: 6
tree:
  selector:
    memory: false
    children:
      - include: no_such_file.yaml
