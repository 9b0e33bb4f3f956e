# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""GelSight calibration from simulated ball presses: circles, gradients, modulus, file round trip, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from safetensors.numpy import save_file

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.calibration import GelSightCalibration, fit_calibration
from tactile_field_ros.sensors.calibration_data import BallPressConfig, ball_press_frames, split_session
from tactile_field_ros.sensors.contact_circle import detect_contact_circle, sphere_cap_gradients
from tactile_field_ros.synth.tactile import GEL_STIFFNESS, P_MAX
from tactile_field_ros.types import ValidationError

CFG = BallPressConfig(presses=25, seed=0)


@pytest.fixture(scope="module")
def session():
    return ball_press_frames(CFG)


@pytest.fixture(scope="module")
def calibration(session):
    refs, presses, forces = split_session(session)
    return fit_calibration(refs, presses, CFG.ball_radius_m, P_MAX, forces)


@pytest.fixture(scope="module")
def held_out():
    return ball_press_frames(BallPressConfig(presses=8, seed=11, reference_frames=1))[1:]


def _true_circle_px(frame, shape):
    rows, cols = shape
    px = (mini.SENSING_WIDTH_M / cols, mini.SENSING_HEIGHT_M / rows)
    a = np.sqrt(2 * CFG.ball_radius_m * frame.depth_m - frame.depth_m**2)
    return ((frame.centre_xy_m[0] + mini.SENSING_WIDTH_M / 2) / px[0],
            (frame.centre_xy_m[1] + mini.SENSING_HEIGHT_M / 2) / px[1], a / np.sqrt(px[0] * px[1]), px)


def test_contact_circle_found_where_the_ball_was(calibration, held_out):
    recon = calibration.reconstructor()
    for frame in held_out:
        change = np.linalg.norm(recon.colour_difference(frame.image), axis=2)
        circle = detect_contact_circle(change, calibration.contact_threshold)
        cx, cy, radius, _ = _true_circle_px(frame, recon.shape)
        assert circle is not None
        assert abs(circle.cx - cx) < 0.5 and abs(circle.cy - cy) < 0.5
        assert abs(circle.radius - radius) < 1.0  # measured ~0.4 px over (blur), on 7-20 px radii


def test_gradients_of_held_out_presses_are_recovered(calibration, held_out):
    recon = calibration.reconstructor()
    errs, scale = [], []
    for frame in held_out:
        cx, cy, radius, px = _true_circle_px(frame, recon.shape)
        from tactile_field_ros.sensors.contact_circle import ContactCircle

        gx_t, gy_t, r_rel = sphere_cap_gradients(recon.shape, ContactCircle(cx, cy, radius, 0), CFG.ball_radius_m, px)
        gx, gy = recon.gradients(recon.colour_difference(frame.image))
        inner = r_rel < 0.85
        errs.append(np.hypot(gx - gx_t, gy - gy_t)[inner])
        scale.append(np.hypot(gx_t, gy_t)[inner])
    rms = float(np.sqrt(np.mean(np.concatenate(errs) ** 2)))
    mean_slope = float(np.mean(np.concatenate(scale)))
    assert rms < 0.15 * mean_slope + 0.02  # measured ~0.06 of the mean slope


def test_modulus_and_forces(calibration, held_out):
    # the simulated gel is a Winkler bed of GEL_STIFFNESS; the fit only saw images and forces
    assert calibration.winkler_modulus_pa_per_m == pytest.approx(GEL_STIFFNESS, rel=0.1)
    assert calibration.report["force_fit_rel_rms"] < 0.1
    assert calibration.report["circles_found"] == CFG.presses
    recon = calibration.reconstructor()
    cell = recon.pixel_m[0] * recon.pixel_m[1]
    rel = np.array([recon.reconstruct(f.image).depth_m.sum() * cell * calibration.winkler_modulus_pa_per_m / f.force_n
                    - 1.0 for f in held_out])
    # measured on 30 held-out presses: rms 0.04-0.08, worst 0.13-0.2 (deep presses near the pad's edge)
    assert np.sqrt(np.mean(rel**2)) < 0.12
    assert np.abs(rel).max() < 0.3


def test_save_load_round_trip(calibration, tmp_path):
    path = calibration.save(tmp_path / "gs.safetensors")
    back = GelSightCalibration.load(path)
    assert np.array_equal(back.reference, calibration.reference)
    assert np.array_equal(back.lut.table, calibration.lut.table)
    assert back.settings() == calibration.settings()
    assert back.report == calibration.report


def test_bad_files_are_refused(tmp_path, calibration):
    with pytest.raises(FileNotFoundError, match="calibrate-gelsight"):
        GelSightCalibration.load(tmp_path / "missing.safetensors")
    other = tmp_path / "other.safetensors"
    save_file({"x": np.zeros(3, np.float32)}, str(other), metadata={"format": "something-else"})
    with pytest.raises(ValidationError, match="format"):
        GelSightCalibration.load(other)
    junk = tmp_path / "junk.safetensors"
    junk.write_bytes(b"not a safetensors file")
    with pytest.raises(ValidationError, match="not a valid safetensors"):
        GelSightCalibration.load(junk)
    with pytest.raises(ValueError, match="suffix"):
        calibration.save(tmp_path / "gs.npz")


def test_bad_fit_input_is_refused(session):
    refs, presses, forces = split_session(session)
    with pytest.raises(ValidationError, match="or winkler_modulus_pa_per_m"):
        fit_calibration(refs, presses, CFG.ball_radius_m, P_MAX)
    with pytest.raises(ValidationError, match="at least one ball press"):
        fit_calibration(refs, [], CFG.ball_radius_m, P_MAX, [])
    with pytest.raises(ValidationError, match="3 forces for"):
        fit_calibration(refs, presses, CFG.ball_radius_m, P_MAX, forces[:3])
    with pytest.raises(ValidationError, match="press frame 0"):
        fit_calibration(refs, [presses[0][:100]], CFG.ball_radius_m, P_MAX, forces[:1])
    with pytest.raises(ValidationError, match="no contact circle"):
        fit_calibration(refs, refs[:3], CFG.ball_radius_m, P_MAX, [1.0, 1.0, 1.0])
    with pytest.raises(ValidationError, match="ball_radius_m"):
        fit_calibration(refs, presses, -1.0, P_MAX, forces)
