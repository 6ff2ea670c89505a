"""Post-reorientation state admission with and without the correspondence gate (paper Table)."""
