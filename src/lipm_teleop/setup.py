"""ament_python package lipm_teleop; everything it installs is declared in setup.cfg."""

from setuptools import setup

setup()
