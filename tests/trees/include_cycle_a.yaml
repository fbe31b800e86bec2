# expect-line: 3 in include_cycle_b.yaml
tree:
  sequence:
    memory: true
    children:
      - include: include_cycle_b.yaml
