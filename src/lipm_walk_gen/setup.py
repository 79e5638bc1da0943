"""ament_python package lipm_walk_gen: realtime 3D-LIPM walking pattern generator"""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "lipm_walk_gen"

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
    description="realtime 3D-LIPM walking pattern generator",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "walk_generator = lipm_walk_gen.walk_generator_node:main",
            "walk_demo = lipm_walk_gen.walk_demo:main",
            "plot_walk = lipm_walk_gen.plot_walk:main",
        ]
    },
)
