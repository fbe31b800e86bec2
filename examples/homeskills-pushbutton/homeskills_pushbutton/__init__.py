"""homeskills-pushbutton: a push-button device kind and the skill pair that operates it.

- :mod:`homeskills_pushbutton.kind` — the ``push_button`` device kind (entry point in
  ``homeskills.devices``); :mod:`homeskills_pushbutton.body` — its simulated body;
- :mod:`homeskills_pushbutton.skills` — ``push_button.on`` / ``push_button.off`` (entry points in
  ``homeskills.skills``), which use nothing but the ``skills.Robot`` protocol.

The package itself imports nothing, so loading the skills never loads the simulator's side.
"""
