# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The RViz 2 config and the Foxglove layout name only topics, with types, that the package publishes.

What is published is derived, never listed here: the output ports of every node component (resolved
in the root namespace, as ``ros2 launch`` starts them) plus the topics of the demo's message tour
recording (the superlevel markers are drawn there, not by a node). RViz display classes are mapped
to the one message type each RViz plugin subscribes to.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.convert.field import FIELD_CHANNEL
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.field_predictor import VIEW_FRAME
from tactile_field_ros_nodes.graph import COMPONENTS, component_class
from tactile_field_ros_nodes.jobs.demo import message_tour

RVIZ_CONFIG = Path(__file__).resolve().parents[1] / "rviz" / "tactile_field.rviz"
FOXGLOVE_LAYOUT = Path(__file__).resolve().parents[1] / "foxglove" / "tactile_field.json"

#: The message type each RViz 2 default display plugin subscribes to (rviz_default_plugins).
RVIZ_DISPLAY_TYPES = {
    "rviz_default_plugins/PointCloud2": "sensor_msgs/msg/PointCloud2",
    "rviz_default_plugins/MarkerArray": "visualization_msgs/msg/MarkerArray",
    "rviz_default_plugins/Path": "nav_msgs/msg/Path",
    "rviz_default_plugins/Image": "sensor_msgs/msg/Image",
}
#: Message types Foxglove's 3D panel renders from a topic.
FOXGLOVE_3D_TYPES = {"sensor_msgs/msg/PointCloud2", "visualization_msgs/msg/MarkerArray", "nav_msgs/msg/Path",
                     "geometry_msgs/msg/PoseStamped"}


def root_name(topic: str) -> str:
    """A port's topic as a node in the root namespace publishes it."""
    return topic if topic.startswith("/") else "/" + topic


@pytest.fixture(scope="module")
def published(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """Topic -> type of everything the nodes and the demo's message tour publish."""
    topics: dict[str, str] = {}
    for name in COMPONENTS:
        for port in component_class(name).outputs().values():
            topics[root_name(port.topic)] = port.ros_type or registry.default_typename(port.msg_type)
    out = tmp_path_factory.mktemp("tour")
    message_tour(out)
    for topic in open_recording(out / "messages.mcap").topics():
        topics.setdefault(root_name(topic.name), topic.type)
    return topics


def rviz_displays(text: str) -> list[dict[str, Any]]:
    """Every display with a topic in an RViz config."""
    config = yaml.safe_load(text)
    return [d for d in config["Visualization Manager"]["Displays"] if "Topic" in d]


def rviz_problems(text: str, published: dict[str, str]) -> list[str]:
    """What in an RViz config names a topic nobody publishes, or one of another type than its display's."""
    problems = []
    for display in rviz_displays(text):
        topic, wanted = display["Topic"]["Value"], RVIZ_DISPLAY_TYPES.get(display["Class"])
        if topic not in published:
            problems.append(f"RViz display {display['Name']!r}: {topic} is not published")
        elif published[topic] != wanted:
            problems.append(f"RViz display {display['Name']!r}: {topic} is {published[topic]}, the display takes "
                            f"{wanted}")
    return problems


def foxglove_topics(text: str) -> list[tuple[str, str]]:
    """(panel kind, topic) for every topic a Foxglove panel of a layout subscribes to."""
    found = []
    for panel_id, config in json.loads(text)["configById"].items():
        kind = panel_id.split("!")[0]
        found += [(kind, topic) for topic in config.get("topics", {})]
        if config.get("imageMode", {}).get("imageTopic"):
            found.append((kind, config["imageMode"]["imageTopic"]))
    return found


def foxglove_problems(text: str, published: dict[str, str]) -> list[str]:
    """What in a Foxglove layout names a topic nobody publishes, or one its panel cannot show."""
    problems = []
    for kind, topic in foxglove_topics(text):
        shows = {"sensor_msgs/msg/Image"} if kind == "Image" else FOXGLOVE_3D_TYPES
        if topic not in published:
            problems.append(f"Foxglove {kind} panel: {topic} is not published")
        elif published[topic] not in shows:
            problems.append(f"Foxglove {kind} panel: {topic} is {published[topic]}, which it does not show")
    return problems


def test_rviz_displays_name_published_topics_of_their_type(published: dict[str, str]) -> None:
    text = RVIZ_CONFIG.read_text()
    assert {d["Class"] for d in rviz_displays(text)} == set(RVIZ_DISPLAY_TYPES), "field, markers, path and image"
    assert rviz_problems(text, published) == []


def test_rviz_colours_fields_by_the_tactile_channel_in_the_fields_frame() -> None:
    text = RVIZ_CONFIG.read_text()
    clouds = [d for d in rviz_displays(text) if d["Class"] == "rviz_default_plugins/PointCloud2"]
    assert "/tactile/predicted_field" in {d["Topic"]["Value"] for d in clouds}
    for cloud in clouds:
        assert cloud["Color Transformer"] == "Intensity" and cloud["Channel Name"] == FIELD_CHANNEL
        assert cloud["Topic"]["Durability Policy"] == "Transient Local", "fields are latched"
    assert yaml.safe_load(text)["Visualization Manager"]["Global Options"]["Fixed Frame"] == VIEW_FRAME


def test_foxglove_layout_names_published_topics_its_panels_show(published: dict[str, str]) -> None:
    text = FOXGLOVE_LAYOUT.read_text()
    assert {kind for kind, _ in foxglove_topics(text)} == {"3D", "Image"}
    assert foxglove_problems(text, published) == []
    field = json.loads(text)["configById"]["3D!tactilefield"]["topics"]["/tactile/predicted_field"]
    assert field["colorField"] == FIELD_CHANNEL


def test_a_misnamed_topic_or_a_wrong_type_is_reported(published: dict[str, str]) -> None:
    rviz = RVIZ_CONFIG.read_text()
    assert rviz_problems(rviz.replace("/planner/path", "/planner/paths"), published) == [
        "RViz display 'Planned path': /planner/paths is not published"]
    assert rviz_problems(rviz.replace("Value: /planner/path", "Value: /tactile/predicted_field"), published) == [
        "RViz display 'Planned path': /tactile/predicted_field is sensor_msgs/msg/PointCloud2, the display takes "
        "nav_msgs/msg/Path"]
    layout = FOXGLOVE_LAYOUT.read_text()
    assert foxglove_problems(layout.replace('"imageTopic": "/camera/color/image_raw"',
                                            '"imageTopic": "/planner/path"'), published) == [
        "Foxglove Image panel: /planner/path is nav_msgs/msg/Path, which it does not show"]
