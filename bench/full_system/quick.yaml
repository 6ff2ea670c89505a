# quick manifest v1: 9 units; written by `python -m app.benchmark.manifest`, frozen afterwards.
schema: frame-manifest/1
name: quick
version: 1
description: 'CI smoke: three objects (one per tier) x three tasks x one placement'
methods:
- frame
- exhaustive
- vlm_direct
faults:
  z_offset_mm: 0.0
  patch_shrink_mm: 0.0
  patch_shrink_scans: 0
  ambiguous_look_rounds: 0
  reorient_outcomes: []
  vla_noop_rate: 0.03
  vla_wrong_flip_rate: 0.03
  vla_drop_rate: 0.005
  vlm_noise: 0.05
  vlm_confusion_rate: 0.01
  vlm_miscount_rate: 0.03
  vlm_missed_counterbore_rate: 0.03
  vlm_duplicate_face_rate: 0.1
  vlm_multiview_penalty: 0.5
  invalid_match_outputs: 0
  agent_scope_omission_rate: 0.1
  agent_relation_expand_rate: 0.5
  agent_rescan_rate: 0.5
  agent_premature_rate: 0.05
  agent_misjudge_rate: 0.03
  agent_skip_look_rate: 0.0
  missing_rate: 0.002
  placement_jitter_mm: 0.3
  placement_yaw_deg: 0.3
  placement_tilt_deg: 0.15
budgets:
  look_rounds: 8
  reorients: 6
  reacquires_per_region: 2
  grounding_attempts: 2
  model_retries: 2
  sort_attempts: 2
timeout_s: 900.0
units_sha256: 4beca85ad712e925a71b7da20f365f6027cb42f17618a94f21df133cfac11d0e
units:
  - {"id": "block-l1.T1a.r0", "object": "block-l1", "task": "T1a", "configuration": "A-up.E-left", "seed": 5000, "required": ["H2-DIA", "H2-POS"]}
  - {"id": "block-l1.T3a.r0", "object": "block-l1", "task": "T3a", "configuration": "F-up.D-left", "seed": 5004, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "block-l1.T5a.r0", "object": "block-l1", "task": "T5a", "configuration": "E-up.F-left", "seed": 5008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "cylinder-l2a.T1a.r0", "object": "cylinder-l2a", "task": "T1a", "configuration": "A-up", "seed": 12000, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "cylinder-l2a.T3a.r0", "object": "cylinder-l2a", "task": "T3a", "configuration": "A-up", "seed": 12004, "required": ["BC-SPACING", "H1-POS", "H3-POS"]}
  - {"id": "cylinder-l2a.T5a.r0", "object": "cylinder-l2a", "task": "T5a", "configuration": "A-up", "seed": 12008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT"]}
  - {"id": "cnc-manifold.T1a.r0", "object": "cnc-manifold", "task": "T1a", "configuration": "A-up.E-left", "seed": 18000, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "cnc-manifold.T3a.r0", "object": "cnc-manifold", "task": "T3a", "configuration": "F-up.C-left", "seed": 18004, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "cnc-manifold.T5a.r0", "object": "cnc-manifold", "task": "T5a", "configuration": "E-up.B-left", "seed": 18008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "A-FLAT", "S1-HEIGHT", "CB3-OD", "CB3-ID", "CB3-SEAT", "CB3-POS", "CB4-OD", "CB4-ID", "CB4-SEAT", "CB4-POS", "CB-CONS", "H5-DIA", "H5-POS"]}
