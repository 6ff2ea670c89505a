"""Cleaning the measurement arm's controller-stamped pose log (app/cell/pose_log.py)."""

from __future__ import annotations

import numpy as np
import pytest

from app.cell.pose_log import clean_pose_log

SPEED = 100.0     # mm/s


def test_encoder_noise_is_smoothed_at_constant_speed() -> None:
    # 200 Hz samples of a constant-speed sweep with 5 µm of seeded position noise
    rng = np.random.default_rng(3)
    t = np.arange(200) / 200.0
    v = SPEED * t + rng.normal(0.0, 0.005, t.size)
    cleaned = clean_pose_log(t, v, smoothing_s=0.04)
    inner = (t > 0.05) & (t < t[-1] - 0.05)
    raw = np.sqrt(np.mean((v - SPEED * t)[inner] ** 2))
    smooth = np.sqrt(np.mean((cleaned.v - SPEED * t)[inner] ** 2))
    assert smooth < 0.5 * raw
    assert cleaned.trimmed == 0 and np.array_equal(cleaned.times, t)


def test_a_quadratic_motion_is_followed_and_zero_smoothing_keeps_the_samples() -> None:
    t = np.linspace(0.0, 1.0, 101)
    v = 3.0 + 20.0 * t + 40.0 * t * t           # accelerating: a local quadratic is exact
    cleaned = clean_pose_log(t, v, smoothing_s=0.05)
    assert cleaned.v == pytest.approx(v, abs=1e-9)
    kept = clean_pose_log(t, v + 0.01 * np.sin(50 * t), smoothing_s=0.0)
    assert kept.v == pytest.approx(v + 0.01 * np.sin(50 * t), abs=0)


def test_mismatched_arrays_a_negative_window_and_unordered_times_are_refused() -> None:
    with pytest.raises(ValueError, match="one value per sample"):
        clean_pose_log(np.zeros(3), np.zeros(2), 0.04)
    with pytest.raises(ValueError, match="must not be negative"):
        clean_pose_log(np.arange(3.0), np.zeros(3), -1.0)
    with pytest.raises(ValueError, match="increase strictly"):
        clean_pose_log(np.array([0.0, 0.2, 0.1]), np.zeros(3), 0.04)


def test_a_v_range_keeps_only_the_steady_stretch_before_smoothing() -> None:
    # accelerate at 2000 mm/s^2 to 100 mm/s (2.5 mm), cruise, decelerate: the corners bend a
    # local quadratic that spans them, so the range must cut them away before the smoothing
    t = np.linspace(0.0, 0.7, 141)
    ramp = 0.05
    v = np.where(t < ramp, 0.5 * 2000 * t ** 2, 2.5 + SPEED * (t - ramp))
    stop = 0.65
    v = np.where(t > stop, v - 0.5 * 2000 * (t - stop) ** 2, v)
    whole = clean_pose_log(t, v, smoothing_s=0.04)
    steady = clean_pose_log(t, v, smoothing_s=0.04, v_range=(3.5, v.max() - 3.5))
    assert steady.trimmed > 10 and whole.trimmed == 0
    cruise = (steady.times > ramp) & (steady.times < stop)
    assert np.all(cruise)
    assert np.abs(steady.v - np.interp(steady.times, t, v)).max() < 1e-9
    near_corner = (t > ramp) & (t < ramp + 0.03)
    assert np.abs(whole.v - v)[near_corner].max() > 1e-3     # what the trim avoids
