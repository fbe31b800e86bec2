"""The physics engine settings every simulated home shares.

One pybullet DIRECT client per world; its settings are the ones measured in ``SIM_NOTES.md``
(50 solver iterations, no split impulse, deterministic overlapping pairs), so the same inputs give
bit-identical trajectories.
"""
from __future__ import annotations

import pybullet as p

__all__ = ["PHYSICS_DT", "STEPS_PER_TICK", "TICK_DT", "GRAVITY", "LATERAL_FRICTION",
           "new_client"]

PHYSICS_DT = 1.0 / 240.0
"""Seconds per physics step."""

STEPS_PER_TICK = 8
"""Physics steps per control tick: one ``yield`` of a motion or a skill."""

TICK_DT = PHYSICS_DT * STEPS_PER_TICK
"""Seconds per control tick (1/30 s)."""

GRAVITY = -9.81
LATERAL_FRICTION = 0.5


def new_client(seed: int = 0) -> int:
    """Connect a fresh DIRECT pybullet client with the shared engine settings; return its id.

    ``seed`` is accepted so that every world is created the same way; pybullet itself draws no
    random numbers in these settings, so the seed only documents the caller's intent.
    """
    del seed
    client = p.connect(p.DIRECT)
    p.resetSimulation(physicsClientId=client)
    p.setPhysicsEngineParameter(fixedTimeStep=PHYSICS_DT, numSolverIterations=50,
                                useSplitImpulse=0, deterministicOverlappingPairs=1,
                                physicsClientId=client)
    p.setGravity(0.0, 0.0, GRAVITY, physicsClientId=client)
    return client
