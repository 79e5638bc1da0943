"""ament_python package lipm_analysis; everything it installs is declared in setup.cfg."""

from setuptools import setup

setup()
