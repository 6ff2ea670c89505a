"""The simulated cell's physical truth, shared by the sim backends of every worker process.

A part placed in the cell has a true configuration, an as-placed pose and a seed; the robot's
sim backend changes them, the profiler and cameras read them. The store is a small SQLite file
(stdlib sqlite3) so separate worker processes see one world, as they would see one real part.
"""

from __future__ import annotations

import json
import sqlite3
import zlib
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

Outcome = Literal["success", "noop", "wrong_flip", "drop"]


class SimFaults(BaseModel):
    """Configurable imperfections of the simulated cell (all draws from the part's seed)."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    z_offset_mm: float = Field(default=0.0, ge=-20, le=20)   # part sits off its nominal height
    patch_shrink_mm: float = Field(default=0.0, ge=0, le=20)
    patch_shrink_scans: int = Field(default=0, ge=0)
    ambiguous_look_rounds: int = Field(default=0, ge=0)       # side views blurred in rounds <= k
    reorient_outcomes: tuple[Outcome, ...] = ()              # forced VLA outcomes, in order
    vla_noop_rate: float = Field(default=0.0, ge=0, le=1)
    vla_wrong_flip_rate: float = Field(default=0.0, ge=0, le=1)
    vla_drop_rate: float = Field(default=0.0, ge=0, le=1)
    vlm_noise: float = Field(default=0.03, ge=0, le=0.5)
    vlm_confusion_rate: float = Field(default=0.0, ge=0, le=1)
    vlm_miscount_rate: float = Field(default=0.0, ge=0, le=1)   # count off by one reads ~true
    vlm_missed_counterbore_rate: float = Field(default=0.0, ge=0, le=1)  # read as plain holes
    vlm_duplicate_face_rate: float = Field(default=0.0, ge=0, le=1)  # side view reads the top
    vlm_multiview_penalty: float = Field(default=0.0, ge=0, le=5)  # x(1+k) per extra slot
    invalid_match_outputs: int = Field(default=0, ge=0)     # first k region matches name junk ids
    # The vlm_direct controller (app/sim/agent.py); FRAME and exhaustive episodes never ask it.
    agent_scope_omission_rate: float = Field(default=0.10, ge=0, le=1)
    agent_relation_expand_rate: float = Field(default=0.5, ge=0, le=1)
    agent_rescan_rate: float = Field(default=0.5, ge=0, le=1)
    agent_premature_rate: float = Field(default=0.05, ge=0, le=1)
    agent_misjudge_rate: float = Field(default=0.03, ge=0, le=1)
    agent_skip_look_rate: float = Field(default=0.0, ge=0, le=1)
    missing_rate: float = Field(default=0.002, ge=0, le=0.5)
    placement_jitter_mm: float = Field(default=0.3, ge=0, le=3)
    placement_yaw_deg: float = Field(default=0.3, ge=0, le=5)
    placement_tilt_deg: float = Field(default=0.15, ge=0, le=3)


class PartState(BaseModel):
    """Everything physical about one part in the cell."""

    model_config = ConfigDict(extra="forbid")
    serial: str
    seed: int
    specification: dict[str, Any]
    specimen: dict[str, Any]
    configuration: str
    placement: dict[str, float]
    location: str = "stage"             # stage | pass | no_pass | review | floor
    faults: SimFaults = SimFaults()
    reorients: int = 0
    scans: int = 0
    matches: int = 0
    applied: dict[str, str] = Field(default_factory=dict)   # command id -> outcome (motions)


def draw(seed: int, *keys: str | int) -> np.random.Generator:
    """A generator for one named draw: reproducible from the part seed and the draw's keys."""
    words = [seed & 0xFFFFFFFF]
    for k in keys:
        words.append(zlib.crc32(str(k).encode()) if not isinstance(k, int) else k & 0xFFFFFFFF)
    return np.random.default_rng(words)


def random_placement(seed: int, faults: SimFaults, *keys: str | int,
                     z_offset_mm: float = 0.0) -> dict[str, float]:
    """An as-placed pose within the cell's calibrated capture range."""
    rng = draw(seed, "placement", *keys)
    j, yaw, tilt = (faults.placement_jitter_mm, np.deg2rad(faults.placement_yaw_deg),
                    np.deg2rad(faults.placement_tilt_deg))
    return {
        "du_mm": float(rng.uniform(-j, j)), "dv_mm": float(rng.uniform(-j, j)),
        "yaw_rad": float(rng.uniform(-yaw, yaw)), "z_offset_mm": float(z_offset_mm),
        "tilt_u_rad": float(rng.uniform(-tilt, tilt)),
        "tilt_v_rad": float(rng.uniform(-tilt, tilt)),
    }


class UnknownPart(KeyError):
    """No part with this serial is in the simulated cell."""


class SimWorld:
    """The shared physical state of the simulated cell, in one SQLite file."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._connect() as con:
            con.execute("CREATE TABLE IF NOT EXISTS parts (serial TEXT PRIMARY KEY, state TEXT)")

    @contextmanager
    def _connect(self) -> Iterator[sqlite3.Connection]:
        con = sqlite3.connect(self.path, timeout=10.0, isolation_level=None)
        try:
            con.execute("PRAGMA journal_mode=WAL")
            con.execute("PRAGMA busy_timeout=10000")
            yield con
        finally:
            con.close()

    def place(self, part: PartState) -> None:
        """Put a part in the cell (replacing any part with the same serial)."""
        with self._connect() as con:
            con.execute("INSERT OR REPLACE INTO parts VALUES (?, ?)",
                        (part.serial, part.model_dump_json()))

    def get(self, serial: str) -> PartState:
        """The current physical state of a part."""
        with self._connect() as con:
            row = con.execute("SELECT state FROM parts WHERE serial = ?", (serial,)).fetchone()
        if row is None:
            raise UnknownPart(serial)
        return PartState.model_validate(json.loads(row[0]))

    def update(self, serial: str, change: Callable[[PartState], PartState]) -> PartState:
        """Atomically replace a part's state by `change(state)`."""
        with self._connect() as con:
            con.execute("BEGIN IMMEDIATE")
            try:
                row = con.execute("SELECT state FROM parts WHERE serial = ?",
                                  (serial,)).fetchone()
                if row is None:
                    raise UnknownPart(serial)
                new = change(PartState.model_validate(json.loads(row[0])))
                con.execute("UPDATE parts SET state = ? WHERE serial = ?",
                            (new.model_dump_json(), serial))
                con.execute("COMMIT")
            except BaseException:
                con.execute("ROLLBACK")
                raise
        return new


def new_part(serial: str, specification: dict[str, Any], specimen: dict[str, Any],
             configuration: str, seed: int, faults: SimFaults | None = None) -> PartState:
    """A part as it arrives in the cell: in `configuration`, placed within the capture range."""
    f = faults or SimFaults()
    return PartState(serial=serial, seed=seed, specification=specification, specimen=specimen,
                     configuration=configuration, faults=f,
                     placement=random_placement(seed, f, "arrival", z_offset_mm=f.z_offset_mm))
