"""ament_python package lipm_stabilizer: feedback, whole-body IK and feed-forward torques."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "lipm_stabilizer"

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
    description="stabilizer feedback, whole-body IK and feed-forward torques",
    license="Apache-2.0",
    entry_points={"console_scripts": ["stabilizer = lipm_stabilizer.stabilizer_node:main"]},
)
