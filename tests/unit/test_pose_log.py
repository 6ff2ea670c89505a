"""Cleaning the measurement arm's controller-stamped pose log (app/cell/pose_log.py)."""

from __future__ import annotations

import numpy as np
import pytest

from app.cell.pose_log import CleanedLog, clean_pose_log, time_at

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


def constant_speed_log(v0: float, n: int = 20, speed: float = 50.0,
                       period: float = 0.005) -> CleanedLog:
    t = 10.0 + period * np.arange(n)
    return CleanedLog(t, v0 + speed * (t - 10.0))


def test_a_point_inside_the_log_is_interpolated() -> None:
    log = constant_speed_log(-20.0)
    assert time_at(log, -19.5) == pytest.approx(10.01)


def test_a_sync_point_between_the_steady_start_and_its_first_sample_is_at_constant_speed() -> None:
    # samples 0.25 mm apart; the stretch kept starts at -20.3, its first sample at -20.0: the
    # sync point at -20.05 lies between them, where the arm moved at the same constant speed
    log = constant_speed_log(-20.0, speed=50.0)
    assert time_at(log, -20.05, v_from=-20.3) == pytest.approx(10.0 - 0.05 / 50.0)


def test_a_point_before_the_steady_stretch_or_beyond_a_sample_spacing_is_not_dated() -> None:
    log = constant_speed_log(-20.0, speed=50.0)         # 0.25 mm between samples
    assert time_at(log, -20.05) is None                 # the steady start unknown: no guess
    assert time_at(log, -20.5, v_from=-20.6) is None    # two spacings before the first sample
    assert time_at(log, -20.05, v_from=-20.02) is None  # before the stretch itself
    assert time_at(log, 0.0, v_from=-20.3) is None      # past its end
