"""homeskills-rockertap: operate a rocker switch with a quick tap instead of a slow press."""
from homeskills_rockertap.tap import RockerTapOff, RockerTapOn

__all__ = ["RockerTapOn", "RockerTapOff"]
