"""Thin ROS 1 shells (nodes) around the pure core."""
