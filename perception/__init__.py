"""Perception layer: RGB-D frames, point clouds (open3d), candidate sampling, patch features."""
from perception.candidates import prior_log_weights, sample_candidates
from perception.cloud import RegisteredCloud, project_points
from perception.features import PADDING_MODES, PatchFeatures
from perception.frame import Frame

__all__ = ["Frame", "RegisteredCloud", "project_points", "sample_candidates",
           "prior_log_weights", "PatchFeatures", "PADDING_MODES"]
