"""The domain imports no I/O, persistence, web or outer-package code (STYLE.md habit 1)."""

from __future__ import annotations

import ast
from pathlib import Path

DOMAIN = Path(__file__).resolve().parents[2] / "app" / "domain"
FORBIDDEN = ("sqlalchemy", "fastapi", "httpx", "uvicorn", "psycopg", "open3d", "yaml",
             "requests", "socket", "subprocess", "sqlite3", "app.ledger", "app.api",
             "app.workers", "app.sim", "app.cell", "app.bootstrap", "app.service",
             "app.catalog")
FORBIDDEN_CALLS = ("open", "print", "input")


def _imports(tree: ast.AST) -> list[str]:
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.append(node.module)
    return names


def test_domain_modules_import_nothing_outside_the_domain() -> None:
    offenders = []
    files = sorted(DOMAIN.rglob("*.py"))
    assert len(files) > 10
    for path in files:
        tree = ast.parse(path.read_text())
        for name in _imports(tree):
            if any(name == f or name.startswith(f + ".") for f in FORBIDDEN):
                offenders.append(f"{path.relative_to(DOMAIN)} imports {name}")
            if name in ("time", "datetime", "random") or name.startswith("numpy.random"):
                offenders.append(f"{path.relative_to(DOMAIN)} imports {name} (clock/randomness)")
        for node in ast.walk(tree):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id in FORBIDDEN_CALLS):
                offenders.append(f"{path.relative_to(DOMAIN)} calls {node.func.id}()")
    assert offenders == []


ENGINE = [*sorted(DOMAIN.rglob("*.py")), DOMAIN.parent / "service.py"]
REAL_BACKENDS = ("xarm", "ljx8000", "realsense", "openpi", "openai", "http")


def test_the_episode_engine_cannot_tell_which_backend_ran() -> None:
    # switching a cell between sim and real devices is configuration only: neither the domain
    # nor the episode service imports a device package or names a backend (a backend is only
    # recorded, as each outcome event's `backend` string)
    offenders = []
    for path in ENGINE:
        tree = ast.parse(path.read_text())
        for name in _imports(tree):
            if name.startswith(("app.cell", "app.sim", "app.workers")):
                offenders.append(f"{path.name} imports {name}")
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) \
                    and node.value in REAL_BACKENDS:
                offenders.append(f"{path.name}:{node.lineno} names backend {node.value!r}")
    assert len(ENGINE) > 10 and offenders == []
