# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What the tests that run real ROS 2 share: finding it, building the package, bounded processes.

ROS 2 comes from the environment ``scripts/ros2_env.sh`` sets up (a sourced Jazzy, ``/opt/ros/jazzy``
or the shared prebuilt core). Every process a test starts runs in its own process group and is
stopped (SIGINT, then SIGTERM, then SIGKILL) when the test ends, so no node outlives its test, and
every wait has a deadline. Discovery stays on loopback with the run's own ``ROS_DOMAIN_ID``.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

PACKAGE = "tactile_field_ros"

#: Directories never copied into a test workspace (build outputs, caches, local data).
WORKSPACE_IGNORED = shutil.ignore_patterns(
    ".venv", ".git", ".ros2_core", "build", "install", "log", "__pycache__", "*.egg-info", ".pytest_cache",
    ".ruff_cache", ".hypothesis", "demo_out", "out", "data", "runs",
)


def ros2_missing_reason() -> str | None:
    """Why ROS 2 Jazzy cannot be used here, or None when rclpy, launch and the ros2 CLI are all present."""
    source = os.environ.get("TACTILE_ROS2_SOURCE", "")
    for module in ("rclpy", "launch", "launch_ros", "launch_testing", "ament_index_python"):
        if importlib.util.find_spec(module) is None:
            where = f" ({source})" if source and source != "none" else ""
            return (f"ROS 2 Jazzy not found: python module {module!r} is missing{where}; run the tests through "
                    "scripts/test.sh (it uses a sourced Jazzy, /opt/ros/jazzy or ../shared/ros2)")
    if shutil.which("ros2") is None:
        return "ROS 2 Jazzy not found: no 'ros2' command on PATH"
    return None


def ros_env(extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment for a ROS 2 process: this run's domain, loopback discovery, unbuffered output."""
    env = dict(os.environ)
    env.setdefault("ROS_DOMAIN_ID", str(os.getpid() % 90 + 10))
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["PYTHONUNBUFFERED"] = "1"
    env.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
    env.update(extra or {})
    return env


def colcon_build(repo_root: Path, workspace: Path, timeout_s: float = 300, symlink_install: bool = False) -> Path:
    """``colcon build`` a copy of the package in ``workspace``; returns the install prefix of the package.

    ``symlink_install`` builds as developers do (``--symlink-install``: Python sources linked, not copied).
    """
    colcon = Path(sys.executable).parent / "colcon"
    if not colcon.exists():
        colcon = Path(shutil.which("colcon") or "colcon")
    src = workspace / "src" / PACKAGE
    shutil.copytree(repo_root, src, ignore=WORKSPACE_IGNORED)
    proc = subprocess.run(
        [str(colcon), "build", "--base-paths", "src", "--event-handlers", "console_direct-",
         *(["--symlink-install"] if symlink_install else [])],
        cwd=workspace, env=ros_env(), capture_output=True, text=True, timeout=timeout_s,
    )
    if proc.returncode != 0:
        raise RuntimeError(f"colcon build failed (exit {proc.returncode}):\n"
                           f"{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}")
    return workspace / "install" / PACKAGE


def installed_env(prefix: Path, extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment after ``source install/setup.bash``: the package's colcon hooks applied over ROS 2's.

    The hooks are read from the install's ``share/<pkg>/package.dsv`` as colcon's setup scripts do, so a
    ``--symlink-install`` build gets its build directory on PYTHONPATH (``pythonpath_develop``) too.
    """
    env = ros_env(extra)

    def prepend(var: str, value: Path) -> None:
        parts = [p for p in env.get(var, "").split(os.pathsep) if p and p != str(value)]
        env[var] = os.pathsep.join([str(value), *parts])

    for line in (prefix / "share" / PACKAGE / "package.dsv").read_text().splitlines():
        kind, _, hook = line.partition(";")
        if kind != "source" or not hook.endswith(".dsv"):
            continue
        for entry in (prefix / hook).read_text().splitlines():
            action, var, *values = entry.split(";")
            if action != "prepend-non-duplicate":
                raise ValueError(f"{prefix / hook}: colcon hook action {action!r} is not handled here")
            for value in values:
                prepend(var, (prefix / value).resolve() if value else prefix)
    prepend("PATH", prefix / "bin")
    return env


@dataclass
class Finished:
    """A stopped process: its exit code and everything it printed (stdout and stderr interleaved)."""

    returncode: int
    output: str


class RosProcess:
    """A ROS 2 command running in its own process group, stopped for certain when the test ends.

    ``with RosProcess([...], env) as proc: ...; result = proc.stop()`` sends SIGINT (what Ctrl-C and
    ``ros2 launch`` send), waits ``grace_s``, then escalates; leaving the block stops it too.
    """

    def __init__(self, cmd: Sequence[str], env: Mapping[str, str], cwd: Path | None = None,
                 log_path: Path | None = None) -> None:
        self.cmd = list(cmd)
        # A file, not a pipe: a chatty node can never block on a full pipe while a test waits for it.
        # One made here is removed by stop() once read; a caller's log_path is the caller's to keep.
        self._own_log = log_path is None
        if log_path is None:
            fd, name = tempfile.mkstemp(prefix="ros2_proc_", suffix=".log")
            os.close(fd)
            log_path = Path(name)
        self._log_path = log_path
        self._log = open(log_path, "w+b")  # noqa: SIM115 - closed in stop()
        self.proc = subprocess.Popen(self.cmd, env=dict(env), cwd=cwd, stdout=self._log, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        self.result: Finished | None = None

    def output_so_far(self) -> str:
        """What the process printed until now (all of it once stopped)."""
        if self.result is not None:
            return self.result.output
        return self._log_path.read_text(errors="replace")

    def wait_for_output(self, text: str, timeout_s: float) -> bool:
        """Whether ``text`` appears in the output within ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if text in self.output_so_far():
                return True
            if self.proc.poll() is not None:
                return text in self.output_so_far()
            time.sleep(0.1)
        return False

    def wait_for_match(self, pattern: str, timeout_s: float) -> re.Match[str] | None:
        """The first match of the regular expression ``pattern`` in the output within ``timeout_s``, or None."""
        deadline = time.monotonic() + timeout_s
        while True:
            found = re.search(pattern, self.output_so_far())
            if found or self.proc.poll() is not None or time.monotonic() >= deadline:
                return found or re.search(pattern, self.output_so_far())
            time.sleep(0.1)

    def _signal_group(self, sig: int) -> None:
        try:
            os.killpg(self.proc.pid, sig)
        except ProcessLookupError:
            pass

    def stop(self, sig: int = signal.SIGINT, grace_s: float = 10.0) -> Finished:
        """Signal the process group, wait, escalate to SIGTERM then SIGKILL; return what it did."""
        if self.result is not None:
            return self.result
        if self.proc.poll() is None:
            self._signal_group(sig)
            try:
                self.proc.wait(timeout=grace_s)
            except subprocess.TimeoutExpired:
                self._signal_group(signal.SIGTERM)
                try:
                    self.proc.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    self._signal_group(signal.SIGKILL)
                    self.proc.wait(timeout=5)
        self._signal_group(signal.SIGKILL)  # children that outlived their parent
        self._log.close()
        out = self._log_path.read_text(errors="replace")
        if self._own_log:
            self._log_path.unlink(missing_ok=True)
        self.result = Finished(self.proc.returncode, out)
        return self.result

    def wait(self, timeout_s: float) -> Finished:
        """Wait for the process to end by itself (stopping it with SIGKILL after ``timeout_s``)."""
        try:
            self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return self.stop(signal.SIGKILL, grace_s=1)
        return self.stop()

    def __enter__(self) -> RosProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def run_bounded(cmd: Sequence[str], env: Mapping[str, str], timeout_s: float = 60,
                cwd: Path | None = None) -> Finished:
    """Run a command to its end with a deadline (its process group killed at the deadline)."""
    return RosProcess(cmd, env, cwd=cwd).wait(timeout_s)
