"""LOOK-based surface correspondence: direct VLM judgment against the gated method (eq. 11-13)."""
