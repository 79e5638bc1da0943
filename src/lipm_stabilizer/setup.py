"""ament_python package lipm_stabilizer; everything it installs is declared in setup.cfg."""

from setuptools import setup

setup()
