"""Perception layer: RGB-D frames, point clouds (open3d), candidate sampling, patch features."""
from perception.frame import Frame

__all__ = ["Frame"]
