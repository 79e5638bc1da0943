"""Shared pieces of the lipm node set: parameter specifications (pure) and their ROS binding."""
