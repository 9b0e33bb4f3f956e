# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The README's promises: two quick-start commands, .ci/run runs the test one, docs match the code."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tactile_field_ros_nodes.cli import build_parser
from tactile_field_ros_nodes.describe import describe
from tactile_field_ros_nodes.graph import COMPONENTS, build_components, load_parameter_file


def _quick_start_commands(readme: str) -> list[str]:
    section = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```bash\n(.*?)```", section, re.S)
    return [line.strip() for block in blocks for line in block.splitlines() if line.strip()]


def test_quick_start_has_exactly_two_commands_and_ci_runs_the_test_one(repo_root: Path) -> None:
    commands = _quick_start_commands((repo_root / "README.md").read_text())
    assert commands == ["scripts/demo.sh", "scripts/test.sh"]
    ci = [line for line in (repo_root / ".ci/run").read_text().splitlines()
          if line.strip() and not line.startswith("#") and not line.startswith("set ") and not line.startswith("cd ")]
    assert ci == ["exec scripts/test.sh"]


def test_node_reference_is_current(repo_root: Path) -> None:
    assert (repo_root / "docs/nodes.md").read_text() == describe(), \
        "run: python -m tactile_field_ros_nodes.describe > docs/nodes.md"


def test_every_readme_subcommand_exists_with_help(repo_root: Path) -> None:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    table = (repo_root / "README.md").read_text().split("## The `tactile-field` tool", 1)[1].split("\n## ", 1)[0]
    listed = re.findall(r"^\| `([a-z-]+)", table, re.M)
    assert set(listed) <= set(sub.choices), set(listed) - set(sub.choices)
    helps = {a.dest: a.help for a in sub._choices_actions}
    for name, p in sub.choices.items():
        assert p.description and helps.get(name), f"{name}: needs a description and a one-line help"


@pytest.mark.parametrize("name", ["capture.yaml", "replay.yaml", "inference.yaml", "synthetic_inference.yaml"])
def test_parameter_files_name_real_nodes_with_valid_parameters(repo_root: Path, name: str) -> None:
    nodes = load_parameter_file(repo_root / "params" / name)
    assert set(nodes) <= set(COMPONENTS)
    from tactile_field_ros_nodes.component import params_from_mapping
    from tactile_field_ros_nodes.graph import component_class

    for node, values in nodes.items():
        params_from_mapping(component_class(node).Params, values)  # raises on any bad key or value
    if name == "synthetic_inference.yaml":
        assert [c.name for c in build_components(repo_root / "params" / name, only=["camera", "planner"])] == [
            "camera", "planner"]
