"""The learning layer's own error: the device store cannot be opened, read or written."""
from __future__ import annotations

from homeskills.errors import HomeskillsError

__all__ = ["StoreError"]


class StoreError(HomeskillsError):
    """The device store cannot be opened or written; nothing in it was changed."""
