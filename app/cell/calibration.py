"""Camera calibration of a cell: hand-eye for the wrist camera, camera-to-base for the fixed one,
the top camera's table-plane homography, each with a residual report, and their write-back into
the cell configuration file.

Arrays in, frozen results out; no I/O except `write_calibration`. Units: mm and degrees, robot
poses as the xArm reports them (x, y, z, roll, pitch, yaw about the fixed base axes, so
R = Rz(yaw) Ry(pitch) Rx(roll)), target poses as 4x4 target-to-camera matrices in mm (as
`cv2.solvePnP` gives them for a board measured in mm).

Hand-eye solves AX = XB (Tsai-Lenz and the other `cv2.calibrateHandEye` methods). Its residual
is what the solver cannot see by itself: with the solution X, every station implies the same
target pose in the frame that does not move (the base for a wrist camera, the gripper for a
fixed camera looking at a gripper-held target); the spread of those implied poses, in mm and
degrees, is the calibration's honest error bar.

Errors: `CalibrationError` (a ValueError) names the degenerate or inconsistent input; a
calibration that would make the cell file invalid is refused and the file left untouched.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import yaml
from pydantic import BaseModel
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from app.cell.config import (
    Calibration,
    CellConfig,
    CellConfigInvalid,
    Homography,
    Pose,
    Transform,
    load_cell_config,
)

METHODS: dict[str, int] = {
    "tsai": cv2.CALIB_HAND_EYE_TSAI,
    "park": cv2.CALIB_HAND_EYE_PARK,
    "horaud": cv2.CALIB_HAND_EYE_HORAUD,
    "andreff": cv2.CALIB_HAND_EYE_ANDREFF,
    "daniilidis": cv2.CALIB_HAND_EYE_DANIILIDIS,
}
MIN_STATIONS = 3          # two relative motions, the least AX = XB is determined by
MIN_ROTATION_DEG = 2.0    # a relative motion turning less than this carries no axis
MIN_AXIS_SPREAD = math.tan(math.radians(2.5))   # singular-value ratio of ~5 deg between axes


class CalibrationError(ValueError):
    """The calibration input is degenerate or inconsistent; the message says how."""


@dataclass(frozen=True)
class RigidResidual:
    """How well the implied constant pose agrees across stations (mm, deg)."""

    frame: str                      # what the implied pose is: "target in base", ...
    stations: int
    translation_rms_mm: float
    translation_max_mm: float
    rotation_rms_deg: float
    rotation_max_deg: float
    per_station_mm: tuple[float, ...]
    per_station_deg: tuple[float, ...]
    implied: tuple[tuple[float, ...], ...]   # the mean implied pose, 4x4 (mm)


@dataclass(frozen=True)
class HomographyResidual:
    """Reprojection residuals of a table-plane homography over its correspondences."""

    points: int
    inliers: int
    rms_px: float          # table points mapped into the image vs the measured pixels
    max_px: float
    rms_mm: float          # measured pixels mapped onto the table vs the table points
    max_mm: float
    inlier_mask: tuple[bool, ...]


# ---- poses ------------------------------------------------------------------------------------


def pose_matrix(pose: Pose) -> np.ndarray:
    """The 4x4 TCP-to-base matrix (mm) of an xArm pose (roll, pitch, yaw about fixed x, y, z)."""
    m = np.eye(4)
    m[:3, :3] = Rotation.from_euler("xyz", [pose.roll, pose.pitch, pose.yaw],
                                    degrees=True).as_matrix()
    m[:3, 3] = [pose.x, pose.y, pose.z]
    return m


def matrix_pose(matrix: np.ndarray) -> Pose:
    """The xArm pose of a 4x4 TCP-to-base matrix (mm, deg); inverse of `pose_matrix`."""
    roll, pitch, yaw = Rotation.from_matrix(matrix[:3, :3]).as_euler("xyz", degrees=True)
    x, y, z = (float(v) for v in matrix[:3, 3])
    return Pose(x=x, y=y, z=z, roll=float(roll), pitch=float(pitch), yaw=float(yaw))


def _rigid(m: Any, what: str) -> np.ndarray:
    a = np.asarray(m, dtype=float)
    if a.shape != (4, 4) or not np.all(np.isfinite(a)):
        raise CalibrationError(f"{what}: a finite 4 x 4 matrix is expected, not shape {a.shape}")
    r = a[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=1e-6) or np.linalg.det(r) < 0:
        raise CalibrationError(f"{what}: the rotation block is not a proper rotation")
    if not np.allclose(a[3], [0, 0, 0, 1]):
        raise CalibrationError(f"{what}: the last row of a homogeneous transform is 0 0 0 1")
    return a


def _inverse(m: np.ndarray) -> np.ndarray:
    inv = np.eye(4)
    inv[:3, :3] = m[:3, :3].T
    inv[:3, 3] = -m[:3, :3].T @ m[:3, 3]
    return inv


def angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    """The rotation angle between the rotation blocks of two 4x4 transforms (deg)."""
    r = a[:3, :3].T @ b[:3, :3]
    return math.degrees(math.acos(float(np.clip((np.trace(r) - 1) / 2, -1.0, 1.0))))


# ---- hand-eye ---------------------------------------------------------------------------------


def _check_motions(grippers: Sequence[np.ndarray]) -> None:
    """AX = XB fixes X only if the relative motions turn about two non-parallel axes."""
    axes = []
    for a, b in pairwise(grippers):
        rotvec = Rotation.from_matrix((_inverse(a) @ b)[:3, :3]).as_rotvec()
        if np.degrees(np.linalg.norm(rotvec)) >= MIN_ROTATION_DEG:
            axes.append(rotvec / np.linalg.norm(rotvec))
    spread = np.linalg.svd(np.asarray(axes), compute_uv=False) if len(axes) >= 2 else (1, 0)
    if spread[1] / spread[0] < MIN_AXIS_SPREAD:
        raise CalibrationError(
            f"the robot poses must turn the tool about at least two non-parallel axes, by "
            f"{MIN_ROTATION_DEG:g} deg or more between stations: with rotations about one axis "
            f"(or none) the transform along that axis is undetermined")


def _spread(implied: Sequence[np.ndarray], frame: str) -> RigidResidual:
    translations = np.asarray([m[:3, 3] for m in implied])
    rotations = Rotation.from_matrix(np.asarray([m[:3, :3] for m in implied]))
    mean_rotation = rotations.mean()
    mean = np.eye(4)
    mean[:3, :3], mean[:3, 3] = mean_rotation.as_matrix(), translations.mean(axis=0)
    dt = np.linalg.norm(translations - mean[:3, 3], axis=1)
    dr = np.degrees((mean_rotation.inv() * rotations).magnitude())
    return RigidResidual(
        frame=frame, stations=len(implied),
        translation_rms_mm=float(np.sqrt(np.mean(dt ** 2))), translation_max_mm=float(dt.max()),
        rotation_rms_deg=float(np.sqrt(np.mean(dr ** 2))), rotation_max_deg=float(dr.max()),
        per_station_mm=tuple(float(v) for v in dt), per_station_deg=tuple(float(v) for v in dr),
        implied=tuple(tuple(float(v) for v in row) for row in mean))


def _solve(moving: list[np.ndarray], target_in_camera: list[np.ndarray],
           method: str) -> np.ndarray:
    if method not in METHODS:
        raise CalibrationError(f"unknown hand-eye method {method!r}; one of {', '.join(METHODS)}")
    r, t = cv2.calibrateHandEye([m[:3, :3] for m in moving], [m[:3, 3] for m in moving],
                                [m[:3, :3] for m in target_in_camera],
                                [m[:3, 3] for m in target_in_camera], method=METHODS[method])
    x = np.eye(4)
    x[:3, :3], x[:3, 3] = np.asarray(r, dtype=float), np.asarray(t, dtype=float).ravel()
    if not np.all(np.isfinite(x)):
        raise CalibrationError("the hand-eye solver returned no finite solution")
    # the solvers return a rotation only up to numerical orthonormality: snap it onto SO(3)
    u, _, vt = np.linalg.svd(x[:3, :3])
    x[:3, :3] = u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt
    return x


def _stations(robot_poses: Sequence[Pose],
              target_in_camera: Sequence[Any]) -> tuple[list[np.ndarray], list[np.ndarray]]:
    if len(robot_poses) != len(target_in_camera):
        raise CalibrationError(f"{len(robot_poses)} robot poses but {len(target_in_camera)} "
                               f"target observations: one of each per station")
    if len(robot_poses) < MIN_STATIONS:
        raise CalibrationError(f"{len(robot_poses)} stations: hand-eye needs at least "
                               f"{MIN_STATIONS} (10 or more for a usable residual)")
    grippers = [pose_matrix(p) for p in robot_poses]
    targets = [_rigid(m, f"target_in_camera[{i}]") for i, m in enumerate(target_in_camera)]
    _check_motions(grippers)
    return grippers, targets


def _transform(x: np.ndarray, residual: RigidResidual, method: str,
               calibrated_at: str | None) -> Transform:
    return Transform.model_validate({"matrix": x.tolist(),
                                     "residual_mm": residual.translation_rms_mm,
                                     "method": method, "calibrated_at": calibrated_at})


def hand_eye(robot_poses: Sequence[Pose], target_in_camera: Sequence[Any], method: str = "tsai",
             calibrated_at: str | None = None) -> tuple[Transform, RigidResidual]:
    """The wrist camera in the TCP frame (eye-in-hand) from stations of a fixed target.

    robot_poses : N TCP poses in the base frame (mm, deg); target_in_camera : N (4, 4)
    target-to-camera matrices (mm) seen at those poses, N >= 3. The residual is the spread of
    the implied target-in-base poses G_i X T_i.
    """
    grippers, targets = _stations(robot_poses, target_in_camera)
    x = _solve(grippers, targets, method)
    residual = _spread([g @ x @ t for g, t in zip(grippers, targets, strict=True)],
                       "target in base")
    return _transform(x, residual, method, calibrated_at), residual


def camera_to_base(robot_poses: Sequence[Pose], target_in_camera: Sequence[Any],
                   method: str = "tsai",
                   calibrated_at: str | None = None) -> tuple[Transform, RigidResidual]:
    """The fixed camera in the arm's base frame (eye-to-hand) from a target held by the arm.

    As OpenCV documents for eye-to-hand, the same solver is given base-to-gripper (the inverted
    robot poses) and returns camera-to-base C. The residual is the spread of the implied
    target-in-gripper poses G_i^-1 C T_i.
    """
    grippers, targets = _stations(robot_poses, target_in_camera)
    c = _solve([_inverse(g) for g in grippers], targets, method)
    residual = _spread([_inverse(g) @ c @ t for g, t in zip(grippers, targets, strict=True)],
                       "target in gripper")
    return _transform(c, residual, method, calibrated_at), residual


# ---- table homography -------------------------------------------------------------------------


def _points(a: Any, what: str) -> np.ndarray:
    p = np.asarray(a, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or not np.all(np.isfinite(p)):
        raise CalibrationError(f"{what}: a finite (N, 2) array is expected, not shape {p.shape}")
    return p


def _apply(h: np.ndarray, p: np.ndarray) -> np.ndarray:
    q = np.c_[p, np.ones(len(p))] @ h.T
    return q[:, :2] / q[:, 2:3]


def _normalizer(p: np.ndarray) -> np.ndarray:
    """The similarity taking points to zero mean and RMS distance sqrt(2) from the origin."""
    centre = p.mean(axis=0)
    scale = np.sqrt(2) / max(float(np.sqrt(np.mean(np.sum((p - centre) ** 2, axis=1)))), 1e-12)
    return np.array([[scale, 0, -scale * centre[0]], [0, scale, -scale * centre[1]], [0, 0, 1]])


def _refine(h: np.ndarray, src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """Levenberg-Marquardt in float64 on the reprojection error in `dst` (the ML estimate
    under isotropic detection noise there), from OpenCV's float32 solution."""
    def error(p: np.ndarray) -> np.ndarray:
        return (_apply(np.append(p, 1.0).reshape(3, 3), src) - dst).ravel()

    solution = least_squares(error, h.ravel()[:8], method="lm", xtol=1e-15, ftol=1e-15)
    return np.append(solution.x, 1.0).reshape(3, 3)


def fit_homography(pixels: Any, table_mm: Any, *, ransac_px: float | None = None,
                   calibrated_at: str | None = None) -> tuple[Homography, HomographyResidual]:
    """The top camera's pixel -> table-plane homography from point correspondences.

    pixels : (N, 2) image points (u, v) in px; table_mm : (N, 2) the same points on the table
    (x, y) in mm; N >= 4, not all on one line. The fit runs table -> image, so the error it
    minimizes is in pixels, where detection noise lives, and is inverted; `ransac_px` enables
    RANSAC with that inlier threshold (px). OpenCV's solution is refined in float64 over the
    inliers; residuals are over the inliers.
    """
    px, mm = _points(pixels, "pixels"), _points(table_mm, "table_mm")
    if len(px) != len(mm):
        raise CalibrationError(f"{len(px)} pixels but {len(mm)} table points")
    if len(px) < 4:
        raise CalibrationError(f"{len(px)} correspondences: a homography needs at least 4")
    centred = mm - mm.mean(axis=0)
    if np.linalg.svd(centred, compute_uv=False)[1] <= 1e-6 * max(1.0, np.abs(centred).max()):
        raise CalibrationError("the table points lie on one line: the homography is undetermined")
    if ransac_px is not None and ransac_px <= 0:
        raise CalibrationError("ransac_px must be positive")
    # OpenCV solves in float32: centre and scale both point sets first (Hartley), so the
    # rounding is relative to the layout's extent, not to its distance from the origin
    n_mm, n_px = _normalizer(mm), _normalizer(px)
    threshold = (ransac_px or 3.0) * n_px[0, 0]
    found, mask = cv2.findHomography(_apply(n_mm, mm), _apply(n_px, px),
                                     cv2.RANSAC if ransac_px is not None else 0, threshold)
    if found is None or not np.all(np.isfinite(found)) or abs(np.linalg.det(found)) < 1e-12:
        raise CalibrationError("no homography fits these correspondences (degenerate layout)")
    inliers = (mask.ravel().astype(bool) if ransac_px is not None and mask is not None
               else np.ones(len(px), bool))
    if inliers.sum() < 4:
        raise CalibrationError(f"only {int(inliers.sum())} correspondences lie within "
                               f"{ransac_px} px of any homography: the points do not match")
    table_to_image = np.linalg.inv(n_px) @ _refine(found / found[2, 2], _apply(n_mm, mm[inliers]),
                                                   _apply(n_px, px[inliers])) @ n_mm
    h = np.linalg.inv(table_to_image)
    h /= h[2, 2]
    err_px = np.linalg.norm(_apply(table_to_image, mm[inliers]) - px[inliers], axis=1)
    err_mm = np.linalg.norm(_apply(h, px[inliers]) - mm[inliers], axis=1)
    residual = HomographyResidual(
        points=len(px), inliers=int(inliers.sum()),
        rms_px=float(np.sqrt(np.mean(err_px ** 2))), max_px=float(err_px.max()),
        rms_mm=float(np.sqrt(np.mean(err_mm ** 2))), max_mm=float(err_mm.max()),
        inlier_mask=tuple(bool(v) for v in inliers))
    homography = Homography.model_validate({"matrix": h.tolist(), "residual_px": residual.rms_px,
                                            "calibrated_at": calibrated_at})
    return homography, residual


# ---- write-back -------------------------------------------------------------------------------

_SECTION = re.compile(r"^calibration[ \t]*:")
_TOP_LEVEL = re.compile(r"^[^\s#]")


def _splice(text: str, block: str) -> str:
    """`text` with its top-level `calibration:` block replaced by `block` (or `block` appended).

    The block runs from its key to the next top-level line; blank and column-0 comment lines
    just before that line stay with what follows, so the rest of the file is kept byte for byte.
    """
    lines = text.splitlines(keepends=True)
    start = next((i for i, line in enumerate(lines) if _SECTION.match(line)), None)
    if start is None:
        sep = "" if not text or text.endswith("\n") else "\n"
        return text + sep + block
    end = next((i for i in range(start + 1, len(lines)) if _TOP_LEVEL.match(lines[i])),
               len(lines))
    while end > start + 1 and (not lines[end - 1].strip() or lines[end - 1].startswith("#")):
        end -= 1
    return "".join(lines[:start]) + block + "".join(lines[end:])


def _entry(key: str, value: BaseModel | Mapping[str, Any] | None) -> Any:
    if key not in Calibration.model_fields:
        raise CalibrationError(f"calibration.{key}: not a calibration entry; one of "
                               f"{', '.join(Calibration.model_fields)}")
    if isinstance(value, BaseModel):
        return value.model_dump(mode="json", exclude_none=True)
    return None if value is None else dict(value)


def write_calibration(config_path: Path,
                      update: Mapping[str, BaseModel | Mapping[str, Any] | None]) -> CellConfig:
    """Merge `update` into the `calibration:` section of a cell YAML file, in place.

    update : entry name (wrist_hand_eye, top_camera_to_base, table_homography) -> a Transform or
    Homography (or its mapping), or None to remove the entry. Everything outside the section is
    kept byte for byte (comments inside it are not). The new file is validated as a whole with
    `load_cell_config` before it replaces the old one; if it does not validate, CellConfigInvalid
    is raised and the file is left unchanged. Returns the validated configuration.
    """
    text = config_path.read_text(encoding="utf-8")
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise CellConfigInvalid(str(config_path), [("(file)", str(exc))]) from None
    if not isinstance(document, dict):
        raise CellConfigInvalid(str(config_path), [("(root)", "not a YAML mapping")])
    current = document.get("calibration") or {}
    if not isinstance(current, dict):
        raise CellConfigInvalid(str(config_path), [("calibration", "not a mapping")])
    merged = dict(current)
    for key, value in update.items():
        entry = _entry(key, value)
        if entry is None:
            merged.pop(key, None)
        else:
            merged[key] = entry
    merged = {**{k: merged[k] for k in Calibration.model_fields if k in merged}, **merged}
    block = yaml.safe_dump({"calibration": merged}, sort_keys=False, default_flow_style=None,
                           allow_unicode=True)
    new_text = _splice(text, block)
    reread = yaml.safe_load(new_text)
    unchanged = {k: v for k, v in document.items() if k != "calibration"}
    if not isinstance(reread, dict) or reread.get("calibration") != merged or \
            {k: v for k, v in reread.items() if k != "calibration"} != unchanged:
        raise CalibrationError(f"{config_path}: the calibration section could not be located "
                               f"unambiguously (is `calibration:` written at column 0?)")
    # written beside the file and swapped in only once it validates: a refused or interrupted
    # write leaves the old file as it was
    fd, tmp_name = tempfile.mkstemp(prefix=f".{config_path.name}.", dir=config_path.parent)
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as out:
            out.write(new_text)
        config = load_cell_config(tmp)
        os.chmod(tmp, config_path.stat().st_mode & 0o7777)
        os.replace(tmp, config_path)
    except CellConfigInvalid as exc:
        raise CellConfigInvalid(str(config_path), exc.errors) from None
    finally:
        tmp.unlink(missing_ok=True)
    return config

