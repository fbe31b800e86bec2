"""The perception layer's own error."""
from __future__ import annotations

from homeskills.errors import HomeskillsError

__all__ = ["PerceptionError"]


class PerceptionError(HomeskillsError):
    """A capture cannot be used: empty point cloud, device out of view, ..."""
