"""The executive's behaviours, one concept per module; :data:`LEAF_NODES` lists them all."""
from executive.nodes.act import Act, Verify
from executive.nodes.base import ExecutiveNode, GeneratorNode
from executive.nodes.conditions import (AllPosesConverged, AlreadyDone, Applicable, Converged,
                                        Labelled)
from executive.nodes.navigation import NavToDevice, NavToPose
from executive.nodes.perceive import Perceive
from executive.nodes.practice import ChoosePracticePose, MarkPoseConverged, Practising, RegisterDevice
from executive.nodes.record import Record
from executive.nodes.select import SelectPoint

LEAF_NODES = (NavToPose, NavToDevice, Perceive, SelectPoint, Act, Verify, Record, Converged,
              Labelled, Applicable, AlreadyDone, AllPosesConverged, RegisterDevice, ChoosePracticePose,
              MarkPoseConverged, Practising)

__all__ = ["ExecutiveNode", "GeneratorNode", "LEAF_NODES"] + [c.__name__ for c in LEAF_NODES]
