"""Skill layer: the plugin API (Skill, Outcome, Sensed, SafeZone, the Robot protocol) and the
built-in skills, discovered through the entry-point group ``homeskills.skills``."""
from skills.api import Outcome, SafeZone, Sensed, Skill, SkillRun, sense
from skills.params import REQUIRED, Param
from skills.robot import MotionResult, Motion, Pose2D, Robot

__all__ = ["Outcome", "SafeZone", "Sensed", "Skill", "SkillRun", "sense", "Param", "REQUIRED",
           "MotionResult", "Motion", "Pose2D", "Robot"]
