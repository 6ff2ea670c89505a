"""Routes of the reports capability (being built)."""

from __future__ import annotations

from fastapi import APIRouter

router = APIRouter()
