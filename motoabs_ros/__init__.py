"""motoabs_ros: a motorcycle ABS (ECU and bike) after Lu & Shih (2004), as a pure core and ROS 2
nodes."""

__version__ = "0.1.0"
