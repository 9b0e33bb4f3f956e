# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The README's workstation commands hold for a ``colcon build`` install under real ROS 2.

Every ``ros2`` line of the README section ``## On a ROS 2 Jazzy workstation`` is checked against the
install: a launch line names an installed launch file and only arguments it declares
(``--show-args``); a ``ros2 run`` line names an installed executable, and for ``tactile-field`` a
subcommand whose ``--help`` knows each option used; ``ros2 bag play`` is run, to its end, on a
capture the installed tool writes. What the launch lines do is run by ``test_launch_graphs.py``.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
from ros2_support import run_bounded

README = Path(__file__).resolve().parents[1] / "README.md"
SECTION = "## On a ROS 2 Jazzy workstation"
PACKAGE = "tactile_field_ros"


def workstation_commands() -> list[list[str]]:
    """The section's ``ros2 ...`` commands (continuations joined, comments dropped), as argv lists."""
    text = README.read_text()
    section = text[text.index(SECTION):]
    block = re.search(r"```bash\n(.*?)```", section, re.S)
    assert block, f"no bash block under {SECTION!r}"
    joined = block.group(1).replace("\\\n", " ")
    commands = []
    for line in joined.splitlines():
        argv = shlex.split(line, comments=True)
        if argv[:1] == ["ros2"]:
            commands.append(argv)
    return commands


def _of_verb(verb: str) -> list[list[str]]:
    return [argv for argv in workstation_commands() if argv[1] == verb]


def test_the_section_covers_launch_run_and_bag() -> None:
    verbs = {argv[1] for argv in workstation_commands()}
    assert {"launch", "run", "bag"} <= verbs, verbs
    launched = {argv[3] for argv in _of_verb("launch")}
    assert launched == {"capture.launch.py", "replay.launch.py", "inference.launch.py"}


@pytest.mark.parametrize("argv", _of_verb("launch"), ids=lambda argv: argv[3])
def test_launch_lines_use_declared_arguments(ros2_install: dict[str, str], argv: list[str]) -> None:
    assert argv[2] == PACKAGE
    shown = run_bounded(["ros2", "launch", PACKAGE, argv[3], "--show-args"], ros2_install, timeout_s=60)
    assert shown.returncode == 0, shown.output
    declared = set(re.findall(r"^\s+'(\w+)':$", shown.output, re.M))
    used = {arg.split(":=")[0] for arg in argv[4:] if ":=" in arg}
    assert used and used <= declared, f"{argv[3]}: {sorted(used - declared)} not declared (has {sorted(declared)})"


@pytest.mark.parametrize("argv", _of_verb("run"), ids=lambda argv: " ".join(argv[3:5]))
def test_run_lines_name_installed_executables_and_known_options(ros2_install: dict[str, str],
                                                                argv: list[str]) -> None:
    assert argv[2] == PACKAGE
    prefix = Path(ros2_install["AMENT_PREFIX_PATH"].split(":")[0])
    assert (prefix / "lib" / PACKAGE / argv[3]).is_file(), f"{argv[3]} is not installed"
    if argv[3] == "tactile-field":
        help_ = run_bounded(["ros2", "run", PACKAGE, "tactile-field", argv[4], "--help"], ros2_install, timeout_s=60)
        assert help_.returncode == 0, help_.output
        for option in (a for a in argv[5:] if a.startswith("--")):
            assert option in help_.output, f"tactile-field {argv[4]} has no {option}"


def test_bag_play_of_a_capture_made_by_the_installed_tool(ros2_install: dict[str, str], tmp_path: Path) -> None:
    (play,) = _of_verb("bag")
    assert play[2] == "play"
    synth = next(argv for argv in _of_verb("run") if argv[3:5] == ["tactile-field", "synth"])
    out = synth[synth.index("--out") + 1]
    made = run_bounded(["ros2", "run", PACKAGE, "tactile-field", "synth", "--out", str(tmp_path / out),
                        "--views", "2", "--gelsight-frames", "20", "--width", "64", "--height", "48", "--no-sheet",
                        "--quiet"], ros2_install, timeout_s=180)
    assert made.returncode == 0, made.output
    (capture,) = sorted(tmp_path.glob(play[3]))  # the README's own pattern, where synth --out wrote
    played = run_bounded(["ros2", "bag", "play", str(capture), "--rate", "4"], ros2_install, timeout_s=120)
    assert played.returncode == 0, played.output
    assert "error" not in played.output.lower(), played.output
