"""homeskills on a ROS robot through rosbridge (roslibpy): the ``rosbridge`` robot plugin.

``python -m executive.tour --robot rosbridge --robot-config my_robot.yaml`` drives a real robot
with the same trees and skills as the simulator. See README.md and homeskills' docs/real-robot.md.
"""
from homeskills_rosbridge.plugin import RosbridgeRobotPlugin, SETTINGS

__all__ = ["RosbridgeRobotPlugin", "SETTINGS"]
