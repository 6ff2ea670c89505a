"""Measurement expert: reconstruction, DRF, association, operators and admissibility.

Import from the modules: ``scan`` (height maps and the ``frame-scan`` format), ``model``
(geometry, tasks, records), ``measure`` (``measure_region``), ``diagnosis`` (``diagnose``) and
``failures`` (the stable failure codes). This package module re-exports nothing, so that
``app.domain.acquisition`` and ``diagnosis`` can depend on each other's modules without a cycle.
"""
