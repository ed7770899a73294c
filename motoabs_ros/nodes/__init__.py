"""ROS 2 nodes: thin wrappers that turn messages into core calls and back."""
