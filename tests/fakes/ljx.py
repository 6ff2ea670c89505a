"""Building the fake LJX8_IF library (tests/fakes/ljx8_fake.c) and telling it where it answers."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parent / "ljx8_fake.c"
INJECTIONS = ("FAKE_LJX_FAIL", "FAKE_LJX_CONTROLLER_ERRORS", "FAKE_LJX_LUMINANCE",
              "FAKE_LJX_HS_INTERRUPT_AFTER", "FAKE_LJX_SCENE")


def build_fake_ljx(folder: Path) -> Path:
    """Compile the fake as a shared library in `folder`, as a cell holds the vendor's."""
    out = folder / "libljx8_fake.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", "-pthread", "-Wall", "-Werror",
                    "-o", str(out), str(SOURCE)], check=True, capture_output=True)
    return out


def serve_fake_ljx(env: pytest.MonkeyPatch, port: int, *, points: int | None = None,
                   x_start: int | None = None, x_pitch: int | None = None,
                   scene: str | None = None) -> None:
    """Make the fake's controller answer at 127.0.0.1:`port` with no faults injected, and
    optionally set its profile geometry (points per profile, X start and pitch in 0.01 µm)
    and the scene server its heights come from (``LjxSceneServer.endpoint``, host:port)."""
    for name in INJECTIONS:
        env.delenv(name, raising=False)
    env.setenv("FAKE_LJX_ENDPOINTS", f"127.0.0.1:{port}")
    for name, value in (("POINTS", points), ("X_START", x_start), ("X_PITCH", x_pitch),
                        ("SCENE", scene)):
        if value is not None:
            env.setenv(f"FAKE_LJX_{name}", str(value))
