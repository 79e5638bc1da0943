"""ament_python package lipm_sim: MuJoCo simulation of the walking robot."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "lipm_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="lipm walk team",
    maintainer_email="lipm-walk@example.com",
    description="MuJoCo simulation of the biped: joint servo, sensors, ground truth",
    license="Apache-2.0",
    entry_points={"console_scripts": ["simulator = lipm_sim.simulator_node:main"]},
)
