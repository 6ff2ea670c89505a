"""Calibration helpers against synthetic ground truth: stations generated from a known hand-eye
(or camera-to-base) transform and a known homography, with seeded noise, then recovered.

Bounds: noiseless hand-eye within 0.1 mm / 0.05 deg; a noiseless homography to 1e-6 px; with
noise, the residual tracks the noise level (homography: the expected RMS of a least-squares fit
with 8 parameters, sigma * sqrt(2 - 8/N) per point, within 25 %).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from app.cell.calibration import (
    METHODS,
    CalibrationError,
    angle_deg,
    camera_to_base,
    fit_homography,
    hand_eye,
    matrix_pose,
    pose_matrix,
    write_calibration,
)
from app.cell.config import CellConfigInvalid, Homography, Pose, Transform, load_cell_config

SIM_CELL = Path(__file__).resolve().parents[2] / "specs" / "cells" / "sim.yaml"


def rigid(rotvec_deg: tuple[float, float, float], t: tuple[float, float, float]) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = Rotation.from_rotvec(rotvec_deg, degrees=True).as_matrix()
    m[:3, 3] = t
    return m


def inv(m: np.ndarray) -> np.ndarray:
    return np.linalg.inv(m)


def robot_poses(rng: np.random.Generator, n: int) -> list[Pose]:
    """Stations a wrist camera can see a table target from: tool pointing down, tilted."""
    return [Pose(x=float(rng.uniform(300, 500)), y=float(rng.uniform(-120, 120)),
                 z=float(rng.uniform(250, 400)), roll=float(180 + rng.uniform(-25, 25)),
                 pitch=float(rng.uniform(-25, 25)), yaw=float(rng.uniform(-60, 60)))
            for _ in range(n)]


def perturb(m: np.ndarray, rng: np.random.Generator, sigma_mm: float,
            sigma_deg: float) -> np.ndarray:
    """A target observation with detection noise: rotation and translation jitter."""
    noise = rigid(tuple(rng.normal(0, sigma_deg, 3)), tuple(rng.normal(0, sigma_mm, 3)))
    return m @ noise


CAM_IN_TCP = rigid((2.0, -3.0, 91.0), (12.0, 32.5, 48.0))        # the hand-eye X to recover
TARGET_IN_BASE = rigid((0.0, 0.0, 17.0), (420.0, 15.0, 2.0))


def wrist_stations(seed: int, n: int, sigma_mm: float = 0.0,
                   sigma_deg: float = 0.0) -> tuple[list[Pose], list[np.ndarray]]:
    """Target-to-camera T_i = X^-1 G_i^-1 W, observed with noise."""
    rng = np.random.default_rng(seed)
    poses = robot_poses(rng, n)
    seen = [perturb(inv(CAM_IN_TCP) @ inv(pose_matrix(p)) @ TARGET_IN_BASE, rng, sigma_mm,
                    sigma_deg) for p in poses]
    return poses, seen


# ---- poses ------------------------------------------------------------------------------------


def test_pose_matrix_turns_about_fixed_axes_roll_then_pitch_then_yaw() -> None:
    m = pose_matrix(Pose(x=1, y=2, z=3, roll=0, pitch=0, yaw=90))
    np.testing.assert_allclose(m[:3, :3] @ [1, 0, 0], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(m[:3, 3], [1, 2, 3])
    m = pose_matrix(Pose(x=0, y=0, z=0, roll=90, pitch=90, yaw=0))
    # R = Ry(90) Rx(90): the roll takes the tool y axis to z, the pitch takes z on to x
    np.testing.assert_allclose(m[:3, :3] @ [0, 1, 0], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(m[:3, :3] @ [1, 0, 0], [0, 0, -1], atol=1e-12)


def test_matrix_pose_inverts_pose_matrix() -> None:
    pose = Pose(x=400, y=-20.5, z=310, roll=170, pitch=-12, yaw=33)
    back = matrix_pose(pose_matrix(pose))
    assert back.as_list() == pytest.approx(pose.as_list(), abs=1e-9)


# ---- hand-eye ---------------------------------------------------------------------------------


@pytest.mark.parametrize("method", sorted(METHODS))
def test_hand_eye_recovers_the_wrist_camera_from_exact_stations(method: str) -> None:
    poses, seen = wrist_stations(seed=7, n=12)
    transform, residual = hand_eye(poses, seen, method=method)
    x = transform.as_array()
    assert np.linalg.norm(x[:3, 3] - CAM_IN_TCP[:3, 3]) < 0.1
    assert angle_deg(x, CAM_IN_TCP) < 0.05
    assert residual.frame == "target in base" and residual.stations == 12
    assert residual.translation_max_mm < 0.1 and residual.rotation_max_deg < 0.05
    np.testing.assert_allclose(np.asarray(residual.implied)[:3, 3], TARGET_IN_BASE[:3, 3],
                               atol=0.1)
    assert transform.method == method and transform.residual_mm == residual.translation_rms_mm


def test_hand_eye_residual_grows_with_the_observation_noise() -> None:
    rms_mm, rms_deg, errors = [], [], []
    for sigma in (0.0, 0.2, 1.0):
        poses, seen = wrist_stations(seed=11, n=15, sigma_mm=sigma, sigma_deg=sigma / 5)
        transform, residual = hand_eye(poses, seen)
        rms_mm.append(residual.translation_rms_mm)
        rms_deg.append(residual.rotation_rms_deg)
        errors.append(float(np.linalg.norm(transform.as_array()[:3, 3] - CAM_IN_TCP[:3, 3])))
    assert rms_mm[0] < 1e-6 and rms_mm[0] < rms_mm[1] < rms_mm[2]
    assert rms_deg[0] < 1e-6 and rms_deg[0] < rms_deg[1] < rms_deg[2]
    # the spread is of the noise's own order: neither hidden nor blown up by the solution
    assert 0.1 < rms_mm[1] < 5 * 0.2 * np.sqrt(3) and 0.5 < rms_mm[2] < 5 * np.sqrt(3)
    assert errors[2] < 5.0


def test_camera_to_base_recovers_the_fixed_camera_from_a_gripper_held_target() -> None:
    cam_in_base = rigid((178.0, 3.0, -4.0), (450.0, -30.0, 900.0))   # looking down at the table
    target_in_tcp = rigid((0.0, 0.0, 5.0), (0.0, 0.0, 60.0))
    rng = np.random.default_rng(3)
    poses = robot_poses(rng, 14)
    seen = [inv(cam_in_base) @ pose_matrix(p) @ target_in_tcp for p in poses]
    transform, residual = camera_to_base(poses, seen, calibrated_at="2026-12-13T08:00:00Z")
    c = transform.as_array()
    assert np.linalg.norm(c[:3, 3] - cam_in_base[:3, 3]) < 0.1
    assert angle_deg(c, cam_in_base) < 0.05
    assert residual.frame == "target in gripper" and residual.translation_max_mm < 0.1
    assert transform.calibrated_at == "2026-12-13T08:00:00Z"


def test_hand_eye_refuses_stations_turning_about_a_single_axis() -> None:
    poses = [Pose(x=400 + 10 * i, y=0, z=300, roll=180, pitch=0, yaw=15.0 * i) for i in range(8)]
    seen = [inv(CAM_IN_TCP) @ inv(pose_matrix(p)) @ TARGET_IN_BASE for p in poses]
    with pytest.raises(CalibrationError, match="two non-parallel axes"):
        hand_eye(poses, seen)


def test_hand_eye_refuses_inconsistent_or_too_few_stations() -> None:
    poses, seen = wrist_stations(seed=5, n=10)
    with pytest.raises(CalibrationError, match="10 robot poses but 9 target observations"):
        hand_eye(poses, seen[:9])
    with pytest.raises(CalibrationError, match="2 stations: hand-eye needs at least 3"):
        hand_eye(poses[:2], seen[:2])
    with pytest.raises(CalibrationError, match="unknown hand-eye method 'lsq'; one of tsai"):
        hand_eye(poses, seen, method="lsq")
    bad = [*seen[:4], np.diag([1.0, 1.0, -1.0, 1.0]), *seen[5:]]
    with pytest.raises(CalibrationError, match=r"target_in_camera\[4\]: .*not a proper rotation"):
        hand_eye(poses, bad)


# ---- homography -------------------------------------------------------------------------------

# the top camera 700 mm above the table, slightly tilted: pixels -> table mm
CAMERA_K = np.array([[1400.0, 0.0, 640.0], [0.0, 1400.0, 360.0], [0.0, 0.0, 1.0]])
_R = Rotation.from_rotvec([np.radians(179.0), np.radians(4.0), np.radians(2.0)]).as_matrix()
_IMAGE_FROM_TABLE = CAMERA_K @ np.c_[_R[:, :2], _R @ -np.array([420.0, 10.0, 700.0])]
TRUE_H = np.linalg.inv(_IMAGE_FROM_TABLE) / np.linalg.inv(_IMAGE_FROM_TABLE)[2, 2]


def correspondences(rows: int = 8, cols: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """A grid of table points (mm) around the inspection zone and their exact pixels."""
    x, y = np.meshgrid(np.linspace(300, 540, cols), np.linspace(-110, 130, rows))
    table = np.c_[x.ravel(), y.ravel()]
    q = np.c_[table, np.ones(len(table))] @ _IMAGE_FROM_TABLE.T
    return q[:, :2] / q[:, 2:3], table


def test_fit_homography_recovers_the_table_plane_mapping_exactly() -> None:
    pixels, table = correspondences(rows=2, cols=4)       # 8 points, the brief's minimum
    assert ((pixels > 0) & (pixels < [1280, 720])).all()
    homography, residual = fit_homography(pixels, table, calibrated_at="2026-12-13")
    np.testing.assert_allclose(homography.as_array(), TRUE_H, rtol=1e-6, atol=1e-9)
    assert residual.points == residual.inliers == 8
    assert residual.rms_px < 1e-6 and residual.rms_mm < 1e-6
    assert homography.residual_px == residual.rms_px and homography.calibrated_at == "2026-12-13"


@pytest.mark.parametrize("sigma_px", [0.3, 1.0])
def test_fit_homography_residual_is_the_pixel_noise_level(sigma_px: float) -> None:
    pixels, table = correspondences()
    rng = np.random.default_rng(int(sigma_px * 10))
    noisy = pixels + rng.normal(0.0, sigma_px, pixels.shape)
    homography, residual = fit_homography(noisy, table)
    expected = sigma_px * np.sqrt(2 - 8 / len(table))
    assert residual.rms_px == pytest.approx(expected, rel=0.25)
    # 0.5 mm per pixel (f = 1400 px at 700 mm): the table-side residual follows the scale
    assert 0.45 < residual.rms_mm / residual.rms_px < 0.55
    centre = np.array([[640.0, 360.0, 1.0]])
    got, true = centre @ homography.as_array().T, centre @ TRUE_H.T
    assert np.linalg.norm(got[0, :2] / got[0, 2] - true[0, :2] / true[0, 2]) < sigma_px


def test_fit_homography_with_ransac_sets_gross_outliers_aside() -> None:
    pixels, table = correspondences()
    rng = np.random.default_rng(1)
    noisy = pixels + rng.normal(0.0, 0.3, pixels.shape)
    wrong = [3, 17, 40, 41, 60]
    noisy[wrong] += [45.0, -30.0]                 # mismatched detections
    homography, residual = fit_homography(noisy, table, ransac_px=2.0)
    assert residual.inliers == len(table) - len(wrong)
    assert not any(residual.inlier_mask[i] for i in wrong)
    assert residual.rms_px < 0.5
    _, plain = fit_homography(noisy, table)
    assert plain.rms_px > 5 * residual.rms_px


def test_fit_homography_refuses_degenerate_correspondences() -> None:
    pixels, table = correspondences()
    with pytest.raises(CalibrationError, match="3 correspondences: a homography needs at least 4"):
        fit_homography(pixels[:3], table[:3])
    line = np.c_[np.linspace(0, 100, 8), np.linspace(0, 50, 8)]
    with pytest.raises(CalibrationError, match="on one line"):
        fit_homography(pixels[:8], line)
    with pytest.raises(CalibrationError, match=r"table_mm: a finite \(N, 2\) array"):
        fit_homography(pixels, table[:, :1])
    with pytest.raises(CalibrationError, match="64 pixels but 63 table points"):
        fit_homography(pixels, table[:63])


# ---- write-back -------------------------------------------------------------------------------


def test_write_calibration_round_trips_through_load_cell_config(tmp_path: Path) -> None:
    path = tmp_path / "cell.yaml"
    shutil.copy(SIM_CELL, path)
    head = SIM_CELL.read_text(encoding="utf-8").split("calibration:")[0]
    poses, seen = wrist_stations(seed=2, n=10)
    wrist, _ = hand_eye(poses, seen, calibrated_at="2026-12-13T08:00:00Z")
    pixels, table = correspondences()
    plane, _ = fit_homography(pixels, table)
    written = write_calibration(path, {"wrist_hand_eye": wrist, "table_homography": plane})
    loaded = load_cell_config(path)
    assert loaded == written
    assert loaded.calibration.wrist_hand_eye == wrist
    assert loaded.calibration.table_homography == plane
    assert loaded.calibration.top_camera_to_base is None
    assert path.read_text(encoding="utf-8").startswith(head)     # the rest, byte for byte


def test_write_calibration_keeps_every_other_line_and_removes_with_none(tmp_path: Path) -> None:
    original = SIM_CELL.read_text(encoding="utf-8")
    head, section = original.split("calibration:\n")
    tail = "\n# the devices and poses, as the integrator wrote them\n" + head
    path = tmp_path / "cell.yaml"
    path.write_text("# lab cell 3\ncalibration:\n" + section + tail, encoding="utf-8")
    fixed = Transform(matrix=((1, 0, 0, 450), (0, -1, 0, -30), (0, 0, -1, 900), (0, 0, 0, 1)),
                      residual_mm=0.3, method="tsai")
    write_calibration(path, {"top_camera_to_base": fixed, "wrist_hand_eye": None})
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# lab cell 3\ncalibration:\n") and text.endswith(tail)
    calibration = load_cell_config(path).calibration
    assert calibration.top_camera_to_base == fixed and calibration.wrist_hand_eye is None
    assert calibration.table_homography is not None
    assert calibration.table_homography.residual_px == 0.6


def test_write_calibration_appends_a_missing_section(tmp_path: Path) -> None:
    head = SIM_CELL.read_text(encoding="utf-8").split("calibration:")[0]
    path = tmp_path / "cell.yaml"
    path.write_text(head, encoding="utf-8")
    plane = Homography(matrix=((0.26, 0, 250), (0, -0.26, 100), (0, 0, 1)), residual_px=0.4)
    write_calibration(path, {"table_homography": plane})
    assert path.read_text(encoding="utf-8").startswith(head)
    assert load_cell_config(path).calibration.table_homography == plane


def test_write_calibration_refuses_an_invalid_update_leaving_the_file_unchanged(
        tmp_path: Path) -> None:
    path = tmp_path / "cell.yaml"
    shutil.copy(SIM_CELL, path)
    before = path.read_bytes()
    singular = {"matrix": [[1, 2, 0], [2, 4, 0], [0, 0, 1]], "residual_px": 0.2}
    with pytest.raises(CellConfigInvalid, match=r"calibration.table_homography.matrix: .*singular"):
        write_calibration(path, {"table_homography": singular})
    wrong_kind = Homography(matrix=((1, 0, 0), (0, 1, 0), (0, 0, 1)))
    with pytest.raises(CellConfigInvalid, match=r"calibration.wrist_hand_eye.matrix"):
        write_calibration(path, {"wrist_hand_eye": wrong_kind})
    with pytest.raises(CalibrationError, match="calibration.hand_eye: not a calibration entry"):
        write_calibration(path, {"hand_eye": wrong_kind})
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cell.yaml"]   # no temporary left
