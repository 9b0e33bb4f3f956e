# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""ament_python build of tactile_field_ros: executables to lib/<pkg>, data files to share/<pkg>.

Launch files, parameter files and the viewer configs (rviz/, foxglove/) go to share/<pkg>, where
nodes/share.py finds them through the ament index.
"""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "tactile_field_ros"
#: Installed name -> source folder for the ROS-facing rooms (the same names as nodes/share.py's PYTHON_PACKAGES).
RENAMED_ROOMS = {f"{PACKAGE}_msg_adapters": "msg_adapters", f"{PACKAGE}_nodes": "nodes"}
PACKAGES = find_packages(include=[PACKAGE, PACKAGE + ".*"]) + [
    f"{name}.{sub}" if sub else name
    for name, folder in RENAMED_ROOMS.items()
    for sub in ["", *find_packages(folder)]
]

#: Node executables (``ros2 run tactile_field_ros <name>``) and the command-line tool.
CONSOLE_SCRIPTS = [
    "camera = tactile_field_ros_nodes.executables:camera",
    "gelsight = tactile_field_ros_nodes.executables:gelsight",
    "mocap_relay = tactile_field_ros_nodes.executables:mocap_relay",
    "tactile_fusion = tactile_field_ros_nodes.executables:tactile_fusion",
    "field_predictor = tactile_field_ros_nodes.executables:field_predictor",
    "planner = tactile_field_ros_nodes.executables:planner",
    "recorder = tactile_field_ros_nodes.executables:recorder",
    "tactile-field = tactile_field_ros_nodes.cli:main",
]

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=PACKAGES,
    package_dir=RENAMED_ROOMS,
    package_data={
        "tactile_field_ros.model": ["weights/*.safetensors", "weights/*.json", "configs/*.yaml"],
        "tactile_field_ros.sensors": ["weights/*.safetensors", "weights/*.json"],
    },
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/launch", glob("launch/*launch.py")),
        ("share/" + PACKAGE + "/params", glob("params/*.yaml")),
        ("share/" + PACKAGE + "/rviz", glob("rviz/*.rviz")),
        ("share/" + PACKAGE + "/foxglove", glob("foxglove/*.json")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="tactile_field_ros maintainers",
    maintainer_email="maintainers@tactile-field-ros.invalid",
    description="Neural tactile fields for ROS 2: capture, fusion, monocular prediction and planning.",
    license="Apache-2.0",
    entry_points={"console_scripts": CONSOLE_SCRIPTS},
)
