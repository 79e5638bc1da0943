"""ament_python package lipm_walk_gen; everything it installs is declared in setup.cfg."""

from setuptools import setup

setup()
