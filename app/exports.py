"""Scan exports for engineers' tools: a stored height map as a point cloud (PLY, via open3d)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.domain.metrology.scan import HeightMap, ReturnCode


def scan_points(hm: HeightMap) -> np.ndarray:
    """(N, 3) float64 points in mm, region frame (u, v, w), one per valid return."""
    rows, cols = np.nonzero((hm.code == ReturnCode.VALID) & np.isfinite(hm.height))
    u = hm.meta.origin_u_mm + cols * hm.meta.pitch_u_mm
    v = hm.meta.origin_v_mm + rows * hm.meta.pitch_v_mm
    return np.column_stack([u, v, hm.height[rows, cols]])


def write_ply(hm: HeightMap, path: Path) -> int:
    """Write the valid returns as a PLY point cloud coloured by height; returns the point count."""
    import open3d as o3d  # imported here: it is heavy and only this export needs it

    pts = scan_points(hm)
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    if len(pts):
        w = pts[:, 2]
        span = float(np.ptp(w)) or 1.0
        t = ((w - w.min()) / span)[:, None]
        cloud.colors = o3d.utility.Vector3dVector(np.hstack([t, 0.3 * np.ones_like(t), 1 - t]))
    if not o3d.io.write_point_cloud(path, cloud, write_ascii=False):
        raise OSError(f"open3d could not write {path}")
    return len(pts)
