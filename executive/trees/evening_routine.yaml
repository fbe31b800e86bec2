# yaml-language-server: $schema=../task-tree.schema.json
description: >
  The evening routine in aware_home: both light switches off, then both drawers closed.
  A device that cannot be operated does not stop the others: each light is its own step that
  is allowed to fail (the trace says why), and the drawers follow in any case.
tree:
  sequence:
    name: evening routine
    memory: true
    children:
      - force_success:
          child:
            operate: {device: orange_switch, skill: light_switch.down, tries: 3}
      - force_success:
          child:
            operate: {device: ornate_switch, skill: light_switch.down, tries: 3}
      - include: close_drawers.yaml
