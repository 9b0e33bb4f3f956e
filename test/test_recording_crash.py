# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A real writer process killed with SIGKILL: read back up to its last chunk, then recover."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import textwrap

import pytest
from rosbags.rosbag2 import Reader as RosbagsReader

from tactile_field_ros_msg_adapters.recording import McapRecording, format_info, recover
from tactile_field_ros_nodes.cli import main as cli_main

PAYLOAD = 10_000  # 5 messages (5 x 10031 B records) fill one 50 kB chunk
CHILD = textwrap.dedent("""
    import sys, time
    from tactile_field_ros_msg_adapters.recording import McapRecorder
    path, stop_after = sys.argv[1], int(sys.argv[2])
    rec = McapRecorder(path, chunk_size=50_000, compression="lz4", metadata={"object": "cube"})
    rec.add_topic("/frames", "std_msgs/msg/UInt8MultiArray", "sensor")
    rec.add_topic("/idle", "std_msgs/msg/String", "latched")
    i = 0
    while True:
        body = i.to_bytes(4, "little") * (PAYLOAD // 4)
        rec.write("/frames", 1_000 + i, b"\\x00\\x01\\x00\\x00" + body)
        i += 1
        if i == stop_after:
            print("ready", flush=True)
            time.sleep(120)
        if stop_after < 0 and i % 5 == 0:
            print(i, flush=True)
""").replace("PAYLOAD", str(PAYLOAD))


def _spawn(path, stop_after, repo_root):
    env = dict(os.environ, PYTHONPATH=str(repo_root))
    return subprocess.Popen([sys.executable, "-c", CHILD, str(path), str(stop_after)], stdout=subprocess.PIPE,
                            text=True, env=env, cwd=repo_root)


def _indices(rec):
    return [int.from_bytes(m.data[4:8], "little") for m in rec.messages(topics=["/frames"])]


def test_sigkill_keeps_every_complete_chunk_and_recover_cleans(tmp_path, repo_root):
    path = tmp_path / "killed.mcap"
    child = _spawn(path, 23, repo_root)
    try:
        assert child.stdout.readline().strip() == "ready"
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(timeout=10)
    assert child.returncode == -signal.SIGKILL

    rec = McapRecording(path)
    assert not rec.complete and rec.problems()
    assert _indices(rec) == list(range(20))  # 4 complete chunks; the open one (3 messages) is lost
    assert {t.name: t.count for t in rec.topics()} == {"/frames": 20, "/idle": 0}
    assert rec.metadata()["tactile_field_ros"] == {"object": "cube"}
    assert "Warning:" in format_info(rec.info())

    out = tmp_path / "recovered.mcap"
    report = recover(path, out)
    assert report.messages == 20 and report.topics == 2 and report.problems
    clean = McapRecording(out)
    assert clean.complete and clean.problems() == [] and _indices(clean) == list(range(20))
    assert clean.metadata()["tactile_field_ros"] == {"object": "cube"}
    with RosbagsReader(out) as reader:
        assert sum(1 for _ in reader.messages()) == 20
        assert {c.topic for c in reader.connections} == {"/frames", "/idle"}
    if shutil.which("pymcap-cli") is None:
        pytest.skip("pymcap-cli not installed: the recovered file was checked by our reader and rosbags only")
    doctor = subprocess.run(["pymcap-cli", "doctor", str(out)], capture_output=True, text=True, timeout=60)
    assert doctor.returncode == 0 and "passed MCAP doctor checks" in doctor.stdout, doctor.stdout


def test_sigkill_while_writing_freely_leaves_a_prefix(tmp_path, repo_root):
    path = tmp_path / "running.mcap"
    child = _spawn(path, -1, repo_root)
    try:
        while int(child.stdout.readline()) < 40:  # at least 8 chunks handed to the OS
            pass
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(timeout=10)
    got = _indices(McapRecording(path))
    assert len(got) >= 35 and len(got) % 5 == 0
    assert got == list(range(len(got)))


def test_recover_cli(tmp_path, repo_root, capsys):
    path = tmp_path / "killed.mcap"
    child = _spawn(path, 12, repo_root)
    try:
        assert child.stdout.readline().strip() == "ready"
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(timeout=10)
    out = tmp_path / "fixed.mcap"
    assert cli_main(["recover", str(path), str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert cli_main(["recover", str(path), str(out)]) == 1  # exists, no --force
    assert "exists" in capsys.readouterr().err
    assert cli_main(["info", str(out)]) == 0
    text = capsys.readouterr().out
    assert "Messages:          10" in text and "Topic: /frames | Type: std_msgs/msg/UInt8MultiArray | Count: 10" in text
    assert "Warning" not in text


def test_info_cli_on_external_bag(external_dir, capsys):
    assert cli_main(["info", str(external_dir / "rosbag2/rosbag2_py/test/resources/mcap/talker/talker.mcap")]) == 0
    text = capsys.readouterr().out
    assert "Messages:          20" in text
    assert "Topic: /parameter_events | Type: rcl_interfaces/msg/ParameterEvent | Count: 0" in text


@pytest.mark.parametrize("bad", ["missing.mcap"])
def test_info_cli_missing_file_is_one_line_error(tmp_path, capsys, bad):
    assert cli_main(["info", str(tmp_path / bad)]) == 1
    assert "neither an MCAP file nor a bag directory" in capsys.readouterr().err
