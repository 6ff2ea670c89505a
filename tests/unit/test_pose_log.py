"""Cleaning the measurement arm's pose log (app/cell/pose_log.py)."""

from __future__ import annotations

import numpy as np
import pytest

from app.cell.pose_log import clean_pose_log

SPEED = 100.0     # mm/s


def sweep_log(n: int = 200, hz: float = 100.0, seed: int = 3) -> tuple[np.ndarray, ...]:
    """A constant-speed sweep read at `hz`, each stamp off by up to half its round trip."""
    rng = np.random.default_rng(seed)
    stamp = np.arange(n) / hz
    rtt = rng.uniform(0.3e-3, 0.8e-3, n)
    rtt[[20, 77, 150]] = [6e-3, 4e-3, 9e-3]        # three reads that waited
    read_at = stamp + rng.uniform(-0.5, 0.5, n) * rtt   # when the controller answered
    return stamp, SPEED * read_at, rtt


def test_reads_with_long_round_trips_are_dropped_and_the_rest_smoothed() -> None:
    stamp, v, rtt = sweep_log()
    raw_error = np.abs(v - SPEED * stamp)
    cleaned = clean_pose_log(stamp, v, rtt, smoothing_s=0.04)
    assert cleaned.dropped == 3
    assert not set(np.round(stamp[[20, 77, 150]], 6)) & set(np.round(cleaned.times, 6))
    error = np.abs(cleaned.v - SPEED * cleaned.times)
    inner = (cleaned.times > 0.05) & (cleaned.times < stamp[-1] - 0.05)
    kept = np.isin(stamp, cleaned.times)
    assert raw_error.max() > 0.2                     # a waited read was 0.2 mm off
    assert error[inner].max() < 0.7 * raw_error[kept].max()
    rms = np.sqrt(np.mean(error[inner] ** 2))
    assert rms < 0.6 * np.sqrt(np.mean(raw_error[kept] ** 2))


def test_a_quadratic_motion_is_followed_and_zero_smoothing_keeps_the_reads() -> None:
    t = np.linspace(0.0, 1.0, 101)
    v = 3.0 + 20.0 * t + 40.0 * t * t           # accelerating: a local quadratic is exact
    rtt = np.full(t.shape, 0.5e-3)
    cleaned = clean_pose_log(t, v, rtt, smoothing_s=0.05)
    assert cleaned.dropped == 0
    assert cleaned.v == pytest.approx(v, abs=1e-9)
    kept = clean_pose_log(t, v + 0.01 * np.sin(50 * t), rtt, smoothing_s=0.0)
    assert kept.v == pytest.approx(v + 0.01 * np.sin(50 * t), abs=0)


def test_the_first_and_last_reads_bound_the_log_even_when_slow() -> None:
    t = np.linspace(0.0, 0.5, 51)
    rtt = np.full(t.shape, 0.4e-3)
    rtt[0] = rtt[-1] = 20e-3
    cleaned = clean_pose_log(t, SPEED * t, rtt, smoothing_s=0.04)
    assert (cleaned.times[0], cleaned.times[-1]) == (t[0], t[-1])


def test_mismatched_arrays_and_a_negative_window_are_refused() -> None:
    with pytest.raises(ValueError, match="one value per sample"):
        clean_pose_log(np.zeros(3), np.zeros(2), np.zeros(3), 0.04)
    with pytest.raises(ValueError, match="must not be negative"):
        clean_pose_log(np.zeros(3), np.zeros(3), np.zeros(3), -1.0)


def test_a_v_range_keeps_only_the_steady_stretch_before_smoothing() -> None:
    # accelerate at 2000 mm/s^2 to 100 mm/s (2.5 mm), cruise, decelerate: the corners bend a
    # local quadratic that spans them, so the range must cut them away before the smoothing
    t = np.linspace(0.0, 0.7, 141)
    ramp = 0.05
    v = np.where(t < ramp, 0.5 * 2000 * t ** 2, 2.5 + SPEED * (t - ramp))
    stop = 0.65
    v = np.where(t > stop, v - 0.5 * 2000 * (t - stop) ** 2, v)
    rtt = np.full(t.shape, 0.4e-3)
    whole = clean_pose_log(t, v, rtt, smoothing_s=0.04)
    steady = clean_pose_log(t, v, rtt, smoothing_s=0.04, v_range=(3.5, v.max() - 3.5))
    assert steady.trimmed > 10 and steady.dropped == 0 and whole.trimmed == 0
    cruise = (steady.times > ramp) & (steady.times < stop)
    assert np.all(cruise)
    assert np.abs(steady.v - np.interp(steady.times, t, v)).max() < 1e-9
    near_corner = (t > ramp) & (t < ramp + 0.03)
    assert np.abs(whole.v - v)[near_corner].max() > 1e-3     # what the trim avoids
