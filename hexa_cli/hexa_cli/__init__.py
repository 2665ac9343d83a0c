"""The ``hexa`` command: a thin stand-in for the ``ros2`` CLI, launch and rosbag2 (docs/cli.md)."""
