description: >
  The evening routine in aware_home: both light switches off, then both drawers closed.
  A device that cannot be operated does not stop the others (each step is its own fallback).
tree:
  sequence:
    name: evening routine
    memory: true
    children:
      - operate: {device: orange_switch, skill: light_switch.down, tries: 3}
      - operate: {device: ornate_switch, skill: light_switch.down, tries: 3}
      - include: close_drawers.yaml
