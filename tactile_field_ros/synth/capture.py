# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A scripted capture of one object: the posed image sweep, then the press campaign, tracked by mocap.

``capture_stream(obj, config)`` yields ``(topic, log_time_ns, core message)`` in time order, on the
topics the real nodes publish (DESIGN section 4), so a recorder can write it as an MCAP recording
and the pipeline cannot tell it from a real session. Timeline (host clock, ns):

* ``start_ns + 1 s``: one image (+ camera_info) every ``view_interval_ns`` while the camera moves
  from view to view on its orbits;
* 2 s after the last image: the presses; each press is ``frames_per_press`` GelSight frames at 25 Hz
  (approach, contact, release), followed by ``transfer_ns`` in which the sensor backs off 5 cm,
  moves to the next point and comes in again (no frames are recorded while it moves);
* mocap frames for the camera, the GelSight and the object at 120 Hz over the whole run, stamped on
  the mocap clock (see :mod:`tactile_field_ros.synth.mocap_sim`) and logged when they arrive.

The same object and config give the same messages, bit for bit: every random draw comes from a
generator seeded from ``config.seed`` and a per-stream key.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from tactile_field_ros.geometry import Pose, look_at
from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.synth.camera_sweep import capture_views
from tactile_field_ros.synth.gelsight_sim import GelSightConfig, TactileImager, skin_pressure
from tactile_field_ros.synth.mocap_sim import MocapBody, MocapConfig, MocapStream, simulate_mocap
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.synth.parallel import ordered_map
from tactile_field_ros.synth.press import PressConfig, PressPlan, plan_press, sample_press_points
from tactile_field_ros.synth.render import RenderConfig, d435_intrinsics, render_view
from tactile_field_ros.synth.tactile import GEL_STIFFNESS, MAX_PRESS_DEPTH_M, P_MAX, PRESS_FORCE_N
from tactile_field_ros.synth.trajectory import Trajectory
from tactile_field_ros.types import CameraIntrinsics, ImageFrame, PoseSample, PressureMap

#: Default topics (DESIGN section 4).
TOPICS = {
    "image": "camera/color/image_raw",
    "camera_info": "camera/color/camera_info",
    "gelsight_image": "gelsight/image_raw",
    "pressure_truth": "gelsight/pressure_truth",
    "mocap_camera": "mocap/camera/pose",
    "mocap_gelsight": "mocap/gelsight/pose",
    "mocap_object": "mocap/object/pose",
}
CAMERA_FRAME = "camera_color_optical_frame"
OBJECT_FRAME = "object"
GELSIGHT_PERIOD_NS = int(round(1e9 / mini.FRAME_RATE_HZ))
#: 2026-01-01T00:00:00Z: a realistic epoch, so stamps look like a real recording's.
DEFAULT_START_NS = 1_767_225_600 * 1_000_000_000
#: Upper bounds of a capture, checked before anything is allocated: a typo (``--width 100000``) must be
#: refused, not become a 100000-pixel-wide render. Far above the paper's protocol (640x480, 70 views,
#: 7000 frames) and the D435's largest colour mode (1920x1080).
MAX_IMAGE_SIDE = 4096
MAX_VIEWS = 10_000
MAX_GELSIGHT_FRAMES = 1_000_000


@dataclass(frozen=True)
class CaptureConfig:
    """Everything that shapes one capture run (defaults: the paper's protocol at full size)."""

    seed: int = 0
    views: int = 70
    image_width: int = 640
    image_height: int = 480
    gelsight_frames: int = 7000  # rounded to whole presses
    start_ns: int = DEFAULT_START_NS
    view_interval_ns: int = 500_000_000
    transfer_ns: int = 400_000_000
    object_position: tuple[float, float, float] = (0.45, 0.10, 0.0)
    gelsight_park: tuple[float, float, float] = (0.15, -0.25, 0.15)
    render: RenderConfig = field(default_factory=RenderConfig)
    gelsight: GelSightConfig = field(default_factory=GelSightConfig)
    press: PressConfig = field(default_factory=PressConfig)
    mocap: MocapConfig = field(default_factory=MocapConfig)
    topics: dict[str, str] = field(default_factory=lambda: dict(TOPICS))
    #: Publish poses of lost bodies (tracking_valid False)? A real relay drops them (PoseStamped has no
    #: validity flag), so dropouts show up as gaps; the NatNet packets always carry the flag.
    publish_lost_poses: bool = False
    #: Processes for press planning, renders and GelSight frames (1 = in-process). Results do not depend on it.
    workers: int = 1

    def __post_init__(self) -> None:
        for name, most in (("views", MAX_VIEWS), ("image_width", MAX_IMAGE_SIDE), ("image_height", MAX_IMAGE_SIDE),
                           ("gelsight_frames", MAX_GELSIGHT_FRAMES)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or not 0 < value <= most:
                raise ValueError(f"CaptureConfig.{name}: expected an integer in [1, {most}], got {value!r}")
        if not isinstance(self.workers, int) or self.workers < 1:
            raise ValueError(f"CaptureConfig.workers: expected an integer >= 1, got {self.workers!r}")
        if self.seed < 0:
            raise ValueError(f"CaptureConfig.seed: must be >= 0, got {self.seed}")
        missing = set(TOPICS) - set(self.topics)
        if missing:
            raise ValueError(f"CaptureConfig.topics: missing entries {sorted(missing)}")

    def rng(self, key: int) -> np.random.Generator:
        """A generator for one independent random stream of this capture."""
        return np.random.default_rng(np.random.SeedSequence([int(self.seed), int(key)]))


def _with_offset(pose: Pose, offset_world: np.ndarray) -> Pose:
    return Pose(pose.position + offset_world, pose.orientation)


def _backed_off(pose: Pose, distance: float) -> Pose:
    """``pose`` moved ``distance`` back along its own -z (away from what it faces)."""
    return Pose(pose.position - distance * pose.rotation.as_matrix()[:, 2], pose.orientation)


@dataclass
class CapturePlan:
    """The fully planned capture: views, presses with their timing, and the bodies' true trajectories."""

    obj: SynthObject
    config: CaptureConfig
    intrinsics: CameraIntrinsics
    object_home: Pose
    view_poses: list[Pose]
    view_stamps: list[int]
    presses: list[PressPlan]
    press_starts: list[int]
    object_before_press: list[Pose]
    camera_traj: Trajectory
    gelsight_traj: Trajectory
    object_traj: Trajectory
    mocap: MocapStream
    end_ns: int

    @property
    def gelsight_frame_count(self) -> int:
        """Number of GelSight frames the capture records."""
        return len(self.presses) * self.config.press.frames_per_press

    def object_pose_at_frame(self, press: int, k: int) -> Pose:
        """True object pose in the world at frame ``k`` of press ``press`` (it may slide during the press)."""
        plan = self.presses[press]
        return _with_offset(self.object_before_press[press], plan.slides[k] * plan.slide_dir_world)

    def sensor_pose_at_frame(self, press: int, k: int) -> Pose:
        """True gelsight_skin pose in the world at frame ``k`` of press ``press``."""
        return self.object_pose_at_frame(press, k) @ self.presses[press].sensor_in_object(k)

    def metadata(self) -> dict:
        """JSON-ready description of the object and of the capture (for the recording's metadata)."""
        cfg = self.config
        intr = self.intrinsics
        meta = self.obj.metadata()
        meta.update({
            "world": "tactile_field_ros.synth",
            "capture_seed": int(cfg.seed),
            "P_max_pa": P_MAX,
            "gel_stiffness_pa_per_m": GEL_STIFFNESS,
            "press_force_n": cfg.press.press_force_n,
            "max_press_depth_m": cfg.press.max_depth_m,
            "object_frame": OBJECT_FRAME,
            "object_pose_world": {"position": self.object_home.position.tolist(),
                                  "orientation_xyzw": self.object_home.orientation.tolist()},
            "camera_intrinsics": {"frame_id": intr.frame_id, "width": intr.width, "height": intr.height,
                                  "k": intr.k.tolist(), "distortion_model": intr.distortion_model,
                                  "d": intr.d.tolist()},
            "skin_grid": {"frame_id": mini.SKIN_FRAME, "rows": mini.GRID_ROWS, "cols": mini.GRID_COLS,
                          "width_m": mini.SENSING_WIDTH_M, "height_m": mini.SENSING_HEIGHT_M,
                          "layout": "values[r, c] at x = -W/2 + (c + 0.5) W / cols, "
                                    "y = -H/2 + (r + 0.5) H / rows, z = 0"},
            "gelsight": {"rate_hz": mini.FRAME_RATE_HZ, "image_width": mini.IMAGE_WIDTH,
                         "image_height": mini.IMAGE_HEIGHT, "frame_id": mini.SKIN_FRAME,
                         "frames": self.gelsight_frame_count, "presses": len(self.presses),
                         "frames_per_press": cfg.press.frames_per_press},
            "mocap": {"rate_hz": cfg.mocap.rate_hz, "clock_offset_ns": cfg.mocap.clock_offset_ns,
                      "latency_ns": cfg.mocap.latency_ns, "latency_jitter_ns": cfg.mocap.latency_jitter_ns,
                      "position_noise_m": cfg.mocap.position_noise_m,
                      "orientation_noise_deg": cfg.mocap.orientation_noise_deg,
                      "frame_id": cfg.mocap.frame_id,
                      "bodies": {b.name: {"id": b.body_id, "child_frame_id": b.child_frame_id}
                                 for b in self.mocap.bodies},
                      "stamp_to_host": "host_ns = stamp_ns - clock_offset_ns"},
            "views": len(self.view_poses),
            "start_ns": int(cfg.start_ns),
            "end_ns": int(self.end_ns),
            "topics": dict(cfg.topics),
        })
        return meta


def plan_capture(obj: SynthObject, config: CaptureConfig | None = None) -> CapturePlan:
    """Plan views, presses and trajectories (the expensive physics of the presses happens here)."""
    cfg = config or CaptureConfig()
    yaw = float(cfg.rng(1).uniform(0.0, 2 * np.pi))
    object_home = Pose(np.asarray(cfg.object_position, dtype=np.float64),
                       Rotation.from_euler("z", yaw).as_quat())
    intr = d435_intrinsics(cfg.image_width, cfg.image_height, frame_id=CAMERA_FRAME)
    views = capture_views(obj, object_home, intr, cfg.views)
    t0 = cfg.start_ns + 1_000_000_000
    view_stamps = [t0 + i * cfg.view_interval_ns for i in range(len(views))]
    camera_traj = Trajectory()
    camera_traj.add(cfg.start_ns, views[0])
    for stamp, pose in zip(view_stamps, views):
        camera_traj.add(stamp, pose)

    fpp = cfg.press.frames_per_press
    n_press = max(1, int(round(cfg.gelsight_frames / fpp)))
    rng = cfg.rng(2)
    pts, normals, parts = sample_press_points(obj, int(n_press * 1.3) + 4, rng)
    park = look_at(np.asarray(cfg.gelsight_park), np.asarray(cfg.gelsight_park) - np.array([0.0, 0.0, 1.0]))
    gel_traj = Trajectory()
    gel_traj.add(cfg.start_ns, park)
    object_traj = Trajectory()
    object_traj.add(cfg.start_ns, object_home)
    t = view_stamps[-1] + 2_000_000_000
    gel_traj.add(t - cfg.transfer_ns, park)
    presses: list[PressPlan] = []
    starts: list[int] = []
    before: list[Pose] = []
    current_object = object_home
    rolls = rng.uniform(0, 2 * np.pi, pts.shape[0])
    # a press's physics is in the object frame; only the slide direction needs the (fixed) world rotation
    candidates = ((pts[i], normals[i], int(parts[i]), float(rolls[i])) for i in range(pts.shape[0]))
    planned = ordered_map(_plan_one, candidates, {"obj": obj, "home": object_home, "press": cfg.press}, cfg.workers)
    for plan in planned:
        if len(presses) >= n_press:
            break
        if plan is None:
            continue
        first_pose = current_object @ plan.sensor_in_object(0)
        gel_traj.add(t - cfg.transfer_ns // 2, _backed_off(first_pose, 0.05))
        if plan.slides.max() > 0.0:  # hold the object still until this press starts pushing it
            object_traj.add(t, current_object)
        for k in range(fpp):
            obj_pose = _with_offset(current_object, plan.slides[k] * plan.slide_dir_world)
            gel_traj.add(t + k * GELSIGHT_PERIOD_NS, obj_pose @ plan.sensor_in_object(k))
            if plan.slides[k] > 0.0:
                object_traj.add(t + k * GELSIGHT_PERIOD_NS, obj_pose)
        presses.append(plan)
        starts.append(t)
        before.append(current_object)
        current_object = _with_offset(current_object, plan.slides[-1] * plan.slide_dir_world)
        last_pose = gel_traj.last
        t_end_press = t + (fpp - 1) * GELSIGHT_PERIOD_NS
        gel_traj.add(t_end_press + cfg.transfer_ns // 2, _backed_off(last_pose, 0.05))
        t = t_end_press + GELSIGHT_PERIOD_NS + cfg.transfer_ns
    planned.close()
    if len(presses) < n_press:
        raise RuntimeError(f"plan_capture: only {len(presses)} of {n_press} presses reach {obj.name}")
    end_ns = t + 500_000_000
    gel_traj.add(end_ns, park)
    object_traj.add(end_ns, current_object)
    camera_traj.add(end_ns, views[-1])
    bodies = (MocapBody(1, "camera", CAMERA_FRAME, camera_traj),
              MocapBody(2, "gelsight", mini.SKIN_FRAME, gel_traj),
              MocapBody(3, "object", OBJECT_FRAME, object_traj))
    mocap = simulate_mocap(bodies, cfg.start_ns, end_ns, cfg.mocap, cfg.rng(3))
    return CapturePlan(obj, cfg, intr, object_home, views, view_stamps, presses, starts, before, camera_traj,
                       gel_traj, object_traj, mocap, end_ns)


def _plan_one(state: dict, item: tuple[np.ndarray, np.ndarray, int, float]) -> PressPlan | None:
    point, normal, part, roll = item
    return plan_press(state["obj"], point, normal, part, roll, state["home"], state["press"])


def _render_one(state: dict, index: int) -> np.ndarray:
    cfg: CaptureConfig = state["cfg"]
    # the object does not move during the sweep: it is at home
    return render_view(state["obj"], state["intr"], state["views"][index], state["home"], cfg.render,
                       cfg.rng(1000 + index)).rgb


def _press_frames(state: dict, item: tuple[int, PressPlan]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Tactile images and 24x32 truth of every frame of one press (its own seeded noise stream)."""
    index, plan = item
    cfg: CaptureConfig = state["cfg"]
    imager = state.get("imager")
    if imager is None:
        imager = state["imager"] = TactileImager(cfg.gelsight)
    rng = cfg.rng(10_000 + index)
    frames = []
    for k in range(cfg.press.frames_per_press):
        fine = plan.fine_pressure(k)
        touching = bool(np.any(fine > 0))
        image = imager.image(fine / cfg.gelsight.gel_stiffness if touching else None, rng)
        frames.append((image, skin_pressure(fine, cfg.gelsight.p_max)))
    return frames


def _camera_events(plan: CapturePlan) -> Iterator[tuple[int, int, str, object]]:
    cfg = plan.config
    info = plan.intrinsics
    state = {"obj": plan.obj, "intr": info, "views": plan.view_poses, "home": plan.object_home, "cfg": cfg}
    images = ordered_map(_render_one, range(len(plan.view_poses)), state, cfg.workers)
    for stamp, rgb in zip(plan.view_stamps, images):
        yield stamp, 0, cfg.topics["image"], ImageFrame(stamp, CAMERA_FRAME, "rgb8", rgb)
        yield stamp, 1, cfg.topics["camera_info"], CameraIntrinsics(stamp, CAMERA_FRAME, info.width, info.height,
                                                                    info.k, info.distortion_model, info.d)


def _gelsight_events(plan: CapturePlan) -> Iterator[tuple[int, int, str, object]]:
    cfg = plan.config
    frames = ordered_map(_press_frames, enumerate(plan.presses), {"cfg": cfg}, cfg.workers)
    for start, press_frames in zip(plan.press_starts, frames):
        for k, (image, pressure) in enumerate(press_frames):
            stamp = start + k * GELSIGHT_PERIOD_NS
            yield stamp, 2, cfg.topics["gelsight_image"], ImageFrame(stamp, mini.SKIN_FRAME, "rgb8", image)
            yield stamp, 3, cfg.topics["pressure_truth"], PressureMap(stamp, mini.SKIN_FRAME, pressure)


def _mocap_events(plan: CapturePlan) -> Iterator[tuple[int, int, str, object]]:
    cfg = plan.config
    m = plan.mocap
    topics = [cfg.topics["mocap_camera"], cfg.topics["mocap_gelsight"], cfg.topics["mocap_object"]]
    for k in range(m.frame_numbers.size):
        arrival = int(m.arrival_ns[k])
        stamp = int(m.stamp_ns[k])
        for b, body in enumerate(m.bodies):
            if not (m.valid[b, k] or cfg.publish_lost_poses):
                continue
            pose = Pose(m.positions[b, k], m.orientations[b, k])
            yield arrival, 4 + b, topics[b], PoseSample(stamp, cfg.mocap.frame_id, body.child_frame_id, pose,
                                                        bool(m.valid[b, k]))


def capture_events(plan: CapturePlan) -> Iterator[tuple[str, int, object]]:
    """The planned capture as a time-ordered stream of (topic, log time ns, core message)."""
    counter = itertools.count()
    streams = [((t, prio, next(counter), topic, msg) for t, prio, topic, msg in gen)
               for gen in (_camera_events(plan), _gelsight_events(plan), _mocap_events(plan))]
    for t, _prio, _n, topic, msg in heapq.merge(*streams):
        yield topic, t, msg


def capture_stream(obj: SynthObject, config: CaptureConfig | None = None) -> Iterator[tuple[str, int, object]]:
    """Plan a capture of ``obj`` and yield its messages in time order: (topic, log time ns, message)."""
    return capture_events(plan_capture(obj, config))


__all__ = [
    "DEFAULT_START_NS",
    "MAX_PRESS_DEPTH_M",
    "PRESS_FORCE_N",
    "TOPICS",
    "CaptureConfig",
    "CapturePlan",
    "capture_events",
    "capture_stream",
    "plan_capture",
]
