"""ament_python package lipm_teleop: gamepad teleop of the walk and a virtual gamepad."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "lipm_teleop"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml") + glob("config/*.rviz")),
        (f"share/{PACKAGE}/config/scenarios", glob("config/scenarios/*.yaml")),
        (f"share/{PACKAGE}/launch", glob("launch/*.launch.py")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="lipm walk team",
    maintainer_email="lipm-walk@example.com",
    description="gamepad teleoperation of the walk and a scripted virtual gamepad",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "teleop = lipm_teleop.teleop_node:main",
            "virtual_gamepad = lipm_teleop.virtual_gamepad_node:main",
            "gamepad_bridge = lipm_teleop.gamepad_bridge_node:main",
        ]
    },
)
