# expect-line: 6 in include_cycle_a.yaml
tree:
  include: include_cycle_a.yaml
