"""A stand-in rosbridge server with just enough of a robot to test the adapter against."""
from homeskills_rosbridge.standin.model import StandInRobot
from homeskills_rosbridge.standin.server import TOPICS, StandInServer

__all__ = ["StandInServer", "StandInRobot", "TOPICS"]
