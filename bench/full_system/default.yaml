# default manifest v1: 280 units; written by `python -m app.benchmark.manifest`, frozen afterwards.
schema: frame-manifest/1
name: default
version: 1
description: 'every world object (L1, L2A, L2B, CNC) x its 10 tasks x 2 placements (configuration and
  seed): about 17-21 min on 2 cores'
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
units_sha256: 542a3d59f57f8a7158e419d2ec95b4e3cd5d73dedab07c07356ffa2ecf0a1d42
units:
  - {"id": "block-l1.T1a.r0", "object": "block-l1", "task": "T1a", "configuration": "A-up.E-left", "seed": 50000, "required": ["H2-DIA", "H2-POS"]}
  - {"id": "block-l1.T1b.r0", "object": "block-l1", "task": "T1b", "configuration": "B-up.C-left", "seed": 50001, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "block-l1.T2a.r0", "object": "block-l1", "task": "T2a", "configuration": "D-up.E-left", "seed": 50002, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "block-l1.T2b.r0", "object": "block-l1", "task": "T2b", "configuration": "E-up.F-left", "seed": 50003, "required": ["A-FLAT"]}
  - {"id": "block-l1.T3a.r0", "object": "block-l1", "task": "T3a", "configuration": "F-up.D-left", "seed": 50004, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "block-l1.T3b.r0", "object": "block-l1", "task": "T3b", "configuration": "A-up.E-left", "seed": 50005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "block-l1.T4a.r0", "object": "block-l1", "task": "T4a", "configuration": "B-up.C-left", "seed": 50006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT"]}
  - {"id": "block-l1.T4b.r0", "object": "block-l1", "task": "T4b", "configuration": "D-up.E-left", "seed": 50007, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "block-l1.T5a.r0", "object": "block-l1", "task": "T5a", "configuration": "E-up.F-left", "seed": 50008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "block-l1.T5b.r0", "object": "block-l1", "task": "T5b", "configuration": "F-up.D-left", "seed": 50009, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23"]}
  - {"id": "block-l1.T1a.r1", "object": "block-l1", "task": "T1a", "configuration": "B-up.C-left", "seed": 50020, "required": ["H2-DIA", "H2-POS"]}
  - {"id": "block-l1.T1b.r1", "object": "block-l1", "task": "T1b", "configuration": "D-up.E-left", "seed": 50021, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "block-l1.T2a.r1", "object": "block-l1", "task": "T2a", "configuration": "E-up.F-left", "seed": 50022, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "block-l1.T2b.r1", "object": "block-l1", "task": "T2b", "configuration": "F-up.D-left", "seed": 50023, "required": ["A-FLAT"]}
  - {"id": "block-l1.T3a.r1", "object": "block-l1", "task": "T3a", "configuration": "A-up.E-left", "seed": 50024, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "block-l1.T3b.r1", "object": "block-l1", "task": "T3b", "configuration": "B-up.C-left", "seed": 50025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "block-l1.T4a.r1", "object": "block-l1", "task": "T4a", "configuration": "D-up.E-left", "seed": 50026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT"]}
  - {"id": "block-l1.T4b.r1", "object": "block-l1", "task": "T4b", "configuration": "E-up.F-left", "seed": 50027, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "block-l1.T5a.r1", "object": "block-l1", "task": "T5a", "configuration": "F-up.D-left", "seed": 50028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "block-l1.T5b.r1", "object": "block-l1", "task": "T5b", "configuration": "A-up.E-left", "seed": 50029, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2a.T1a.r0", "object": "block-l2a", "task": "T1a", "configuration": "A-up.E-left", "seed": 51000, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "block-l2a.T1b.r0", "object": "block-l2a", "task": "T1b", "configuration": "C-up.B-left", "seed": 51001, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS"]}
  - {"id": "block-l2a.T2a.r0", "object": "block-l2a", "task": "T2a", "configuration": "D-up.C-left", "seed": 51002, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "block-l2a.T2b.r0", "object": "block-l2a", "task": "T2b", "configuration": "F-up.E-left", "seed": 51003, "required": ["A-FLAT"]}
  - {"id": "block-l2a.T3a.r0", "object": "block-l2a", "task": "T3a", "configuration": "E-up.D-left", "seed": 51004, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2a.T3b.r0", "object": "block-l2a", "task": "T3b", "configuration": "A-up.E-left", "seed": 51005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "block-l2a.T4a.r0", "object": "block-l2a", "task": "T4a", "configuration": "C-up.B-left", "seed": 51006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT"]}
  - {"id": "block-l2a.T4b.r0", "object": "block-l2a", "task": "T4b", "configuration": "D-up.C-left", "seed": 51007, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "block-l2a.T5a.r0", "object": "block-l2a", "task": "T5a", "configuration": "F-up.E-left", "seed": 51008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "block-l2a.T5b.r0", "object": "block-l2a", "task": "T5b", "configuration": "E-up.D-left", "seed": 51009, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2a.T1a.r1", "object": "block-l2a", "task": "T1a", "configuration": "C-up.B-left", "seed": 51020, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "block-l2a.T1b.r1", "object": "block-l2a", "task": "T1b", "configuration": "D-up.C-left", "seed": 51021, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS"]}
  - {"id": "block-l2a.T2a.r1", "object": "block-l2a", "task": "T2a", "configuration": "F-up.E-left", "seed": 51022, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "block-l2a.T2b.r1", "object": "block-l2a", "task": "T2b", "configuration": "E-up.D-left", "seed": 51023, "required": ["A-FLAT"]}
  - {"id": "block-l2a.T3a.r1", "object": "block-l2a", "task": "T3a", "configuration": "A-up.E-left", "seed": 51024, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2a.T3b.r1", "object": "block-l2a", "task": "T3b", "configuration": "C-up.B-left", "seed": 51025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "block-l2a.T4a.r1", "object": "block-l2a", "task": "T4a", "configuration": "D-up.C-left", "seed": 51026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT"]}
  - {"id": "block-l2a.T4b.r1", "object": "block-l2a", "task": "T4b", "configuration": "F-up.E-left", "seed": 51027, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "block-l2a.T5a.r1", "object": "block-l2a", "task": "T5a", "configuration": "E-up.D-left", "seed": 51028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "block-l2a.T5b.r1", "object": "block-l2a", "task": "T5b", "configuration": "A-up.E-left", "seed": 51029, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2b.T1a.r0", "object": "block-l2b", "task": "T1a", "configuration": "C-up.A-left", "seed": 52000, "required": ["H4-DIA", "H4-POS"]}
  - {"id": "block-l2b.T1b.r0", "object": "block-l2b", "task": "T1b", "configuration": "E-up.D-left", "seed": 52001, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "block-l2b.T2a.r0", "object": "block-l2b", "task": "T2a", "configuration": "B-up.F-left", "seed": 52002, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "block-l2b.T2b.r0", "object": "block-l2b", "task": "T2b", "configuration": "D-up.C-left", "seed": 52003, "required": ["A-FLAT"]}
  - {"id": "block-l2b.T3a.r0", "object": "block-l2b", "task": "T3a", "configuration": "F-up.B-left", "seed": 52004, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2b.T3b.r0", "object": "block-l2b", "task": "T3b", "configuration": "C-up.A-left", "seed": 52005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "block-l2b.T4a.r0", "object": "block-l2b", "task": "T4a", "configuration": "E-up.D-left", "seed": 52006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT"]}
  - {"id": "block-l2b.T4b.r0", "object": "block-l2b", "task": "T4b", "configuration": "B-up.F-left", "seed": 52007, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "block-l2b.T5a.r0", "object": "block-l2b", "task": "T5a", "configuration": "D-up.C-left", "seed": 52008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "block-l2b.T5b.r0", "object": "block-l2b", "task": "T5b", "configuration": "F-up.B-left", "seed": 52009, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2b.T1a.r1", "object": "block-l2b", "task": "T1a", "configuration": "E-up.D-left", "seed": 52020, "required": ["H4-DIA", "H4-POS"]}
  - {"id": "block-l2b.T1b.r1", "object": "block-l2b", "task": "T1b", "configuration": "B-up.F-left", "seed": 52021, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "block-l2b.T2a.r1", "object": "block-l2b", "task": "T2a", "configuration": "D-up.C-left", "seed": 52022, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "block-l2b.T2b.r1", "object": "block-l2b", "task": "T2b", "configuration": "F-up.B-left", "seed": 52023, "required": ["A-FLAT"]}
  - {"id": "block-l2b.T3a.r1", "object": "block-l2b", "task": "T3a", "configuration": "C-up.A-left", "seed": 52024, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "block-l2b.T3b.r1", "object": "block-l2b", "task": "T3b", "configuration": "E-up.D-left", "seed": 52025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "block-l2b.T4a.r1", "object": "block-l2b", "task": "T4a", "configuration": "B-up.F-left", "seed": 52026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT"]}
  - {"id": "block-l2b.T4b.r1", "object": "block-l2b", "task": "T4b", "configuration": "D-up.C-left", "seed": 52027, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "block-l2b.T5a.r1", "object": "block-l2b", "task": "T5a", "configuration": "F-up.B-left", "seed": 52028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "A-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "block-l2b.T5b.r1", "object": "block-l2b", "task": "T5b", "configuration": "C-up.A-left", "seed": 52029, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23"]}
  - {"id": "stepped-l1.T1a.r0", "object": "stepped-l1", "task": "T1a", "configuration": "D-up.E-left", "seed": 53000, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS"]}
  - {"id": "stepped-l1.T1b.r0", "object": "stepped-l1", "task": "T1b", "configuration": "A-up.C-left", "seed": 53001, "required": ["S1-HEIGHT"]}
  - {"id": "stepped-l1.T2a.r0", "object": "stepped-l1", "task": "T2a", "configuration": "B-up.F-left", "seed": 53002, "required": ["C-FLAT", "C-DENT"]}
  - {"id": "stepped-l1.T2b.r0", "object": "stepped-l1", "task": "T2b", "configuration": "C-up.A-left", "seed": 53003, "required": ["B-FLAT"]}
  - {"id": "stepped-l1.T3a.r0", "object": "stepped-l1", "task": "T3a", "configuration": "E-up.D-left", "seed": 53004, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "stepped-l1.T3b.r0", "object": "stepped-l1", "task": "T3b", "configuration": "D-up.E-left", "seed": 53005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "stepped-l1.T4a.r0", "object": "stepped-l1", "task": "T4a", "configuration": "A-up.C-left", "seed": 53006, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "stepped-l1.T4b.r0", "object": "stepped-l1", "task": "T4b", "configuration": "B-up.F-left", "seed": 53007, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l1.T5a.r0", "object": "stepped-l1", "task": "T5a", "configuration": "C-up.A-left", "seed": 53008, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "H1-DIA", "H1-DEPTH", "H1-POS", "H2-DIA", "H2-POS", "H-SPACING", "S1-HEIGHT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l1.T5b.r0", "object": "stepped-l1", "task": "T5b", "configuration": "E-up.D-left", "seed": 53009, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "C-FLAT", "C-DENT"]}
  - {"id": "stepped-l1.T1a.r1", "object": "stepped-l1", "task": "T1a", "configuration": "A-up.C-left", "seed": 53020, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS"]}
  - {"id": "stepped-l1.T1b.r1", "object": "stepped-l1", "task": "T1b", "configuration": "B-up.F-left", "seed": 53021, "required": ["S1-HEIGHT"]}
  - {"id": "stepped-l1.T2a.r1", "object": "stepped-l1", "task": "T2a", "configuration": "C-up.A-left", "seed": 53022, "required": ["C-FLAT", "C-DENT"]}
  - {"id": "stepped-l1.T2b.r1", "object": "stepped-l1", "task": "T2b", "configuration": "E-up.D-left", "seed": 53023, "required": ["B-FLAT"]}
  - {"id": "stepped-l1.T3a.r1", "object": "stepped-l1", "task": "T3a", "configuration": "D-up.E-left", "seed": 53024, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "stepped-l1.T3b.r1", "object": "stepped-l1", "task": "T3b", "configuration": "A-up.C-left", "seed": 53025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "stepped-l1.T4a.r1", "object": "stepped-l1", "task": "T4a", "configuration": "B-up.F-left", "seed": 53026, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "stepped-l1.T4b.r1", "object": "stepped-l1", "task": "T4b", "configuration": "C-up.A-left", "seed": 53027, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l1.T5a.r1", "object": "stepped-l1", "task": "T5a", "configuration": "E-up.D-left", "seed": 53028, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "H1-DIA", "H1-DEPTH", "H1-POS", "H2-DIA", "H2-POS", "H-SPACING", "S1-HEIGHT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l1.T5b.r1", "object": "stepped-l1", "task": "T5b", "configuration": "D-up.E-left", "seed": 53029, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2a.T1a.r0", "object": "stepped-l2a", "task": "T1a", "configuration": "E-up.B-left", "seed": 54000, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS"]}
  - {"id": "stepped-l2a.T1b.r0", "object": "stepped-l2a", "task": "T1b", "configuration": "B-up.C-left", "seed": 54001, "required": ["S1-HEIGHT"]}
  - {"id": "stepped-l2a.T2a.r0", "object": "stepped-l2a", "task": "T2a", "configuration": "A-up.D-left", "seed": 54002, "required": ["C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2a.T2b.r0", "object": "stepped-l2a", "task": "T2b", "configuration": "C-up.B-left", "seed": 54003, "required": ["B-FLAT"]}
  - {"id": "stepped-l2a.T3a.r0", "object": "stepped-l2a", "task": "T3a", "configuration": "D-up.A-left", "seed": 54004, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "stepped-l2a.T3b.r0", "object": "stepped-l2a", "task": "T3b", "configuration": "E-up.B-left", "seed": 54005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "stepped-l2a.T4a.r0", "object": "stepped-l2a", "task": "T4a", "configuration": "B-up.C-left", "seed": 54006, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "stepped-l2a.T4b.r0", "object": "stepped-l2a", "task": "T4b", "configuration": "A-up.D-left", "seed": 54007, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2a.T5a.r0", "object": "stepped-l2a", "task": "T5a", "configuration": "C-up.B-left", "seed": 54008, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "H1-DIA", "H1-DEPTH", "H1-POS", "H2-DIA", "H2-POS", "H-SPACING", "S1-HEIGHT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2a.T5b.r0", "object": "stepped-l2a", "task": "T5b", "configuration": "D-up.A-left", "seed": 54009, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2a.T1a.r1", "object": "stepped-l2a", "task": "T1a", "configuration": "B-up.C-left", "seed": 54020, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS"]}
  - {"id": "stepped-l2a.T1b.r1", "object": "stepped-l2a", "task": "T1b", "configuration": "A-up.D-left", "seed": 54021, "required": ["S1-HEIGHT"]}
  - {"id": "stepped-l2a.T2a.r1", "object": "stepped-l2a", "task": "T2a", "configuration": "C-up.B-left", "seed": 54022, "required": ["C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2a.T2b.r1", "object": "stepped-l2a", "task": "T2b", "configuration": "D-up.A-left", "seed": 54023, "required": ["B-FLAT"]}
  - {"id": "stepped-l2a.T3a.r1", "object": "stepped-l2a", "task": "T3a", "configuration": "E-up.B-left", "seed": 54024, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "stepped-l2a.T3b.r1", "object": "stepped-l2a", "task": "T3b", "configuration": "B-up.C-left", "seed": 54025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "stepped-l2a.T4a.r1", "object": "stepped-l2a", "task": "T4a", "configuration": "A-up.D-left", "seed": 54026, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "stepped-l2a.T4b.r1", "object": "stepped-l2a", "task": "T4b", "configuration": "C-up.B-left", "seed": 54027, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2a.T5a.r1", "object": "stepped-l2a", "task": "T5a", "configuration": "D-up.A-left", "seed": 54028, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "H1-DIA", "H1-DEPTH", "H1-POS", "H2-DIA", "H2-POS", "H-SPACING", "S1-HEIGHT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2a.T5b.r1", "object": "stepped-l2a", "task": "T5b", "configuration": "E-up.B-left", "seed": 54029, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2b.T1a.r0", "object": "stepped-l2b", "task": "T1a", "configuration": "D-up.A-left", "seed": 55000, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS"]}
  - {"id": "stepped-l2b.T1b.r0", "object": "stepped-l2b", "task": "T1b", "configuration": "E-up.F-left", "seed": 55001, "required": ["S1-HEIGHT"]}
  - {"id": "stepped-l2b.T2a.r0", "object": "stepped-l2b", "task": "T2a", "configuration": "A-up.B-left", "seed": 55002, "required": ["C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2b.T2b.r0", "object": "stepped-l2b", "task": "T2b", "configuration": "B-up.E-left", "seed": 55003, "required": ["B-FLAT"]}
  - {"id": "stepped-l2b.T3a.r0", "object": "stepped-l2b", "task": "T3a", "configuration": "C-up.D-left", "seed": 55004, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "stepped-l2b.T3b.r0", "object": "stepped-l2b", "task": "T3b", "configuration": "D-up.A-left", "seed": 55005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "stepped-l2b.T4a.r0", "object": "stepped-l2b", "task": "T4a", "configuration": "E-up.F-left", "seed": 55006, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "stepped-l2b.T4b.r0", "object": "stepped-l2b", "task": "T4b", "configuration": "A-up.B-left", "seed": 55007, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2b.T5a.r0", "object": "stepped-l2b", "task": "T5a", "configuration": "B-up.E-left", "seed": 55008, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "H1-DIA", "H1-DEPTH", "H1-POS", "H2-DIA", "H2-POS", "H-SPACING", "S1-HEIGHT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2b.T5b.r0", "object": "stepped-l2b", "task": "T5b", "configuration": "C-up.D-left", "seed": 55009, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2b.T1a.r1", "object": "stepped-l2b", "task": "T1a", "configuration": "E-up.F-left", "seed": 55020, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS"]}
  - {"id": "stepped-l2b.T1b.r1", "object": "stepped-l2b", "task": "T1b", "configuration": "A-up.B-left", "seed": 55021, "required": ["S1-HEIGHT"]}
  - {"id": "stepped-l2b.T2a.r1", "object": "stepped-l2b", "task": "T2a", "configuration": "B-up.E-left", "seed": 55022, "required": ["C-FLAT", "C-DENT"]}
  - {"id": "stepped-l2b.T2b.r1", "object": "stepped-l2b", "task": "T2b", "configuration": "C-up.D-left", "seed": 55023, "required": ["B-FLAT"]}
  - {"id": "stepped-l2b.T3a.r1", "object": "stepped-l2b", "task": "T3a", "configuration": "D-up.A-left", "seed": 55024, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "stepped-l2b.T3b.r1", "object": "stepped-l2b", "task": "T3b", "configuration": "E-up.F-left", "seed": 55025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "stepped-l2b.T4a.r1", "object": "stepped-l2b", "task": "T4a", "configuration": "A-up.B-left", "seed": 55026, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "stepped-l2b.T4b.r1", "object": "stepped-l2b", "task": "T4b", "configuration": "B-up.E-left", "seed": 55027, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2b.T5a.r1", "object": "stepped-l2b", "task": "T5a", "configuration": "C-up.D-left", "seed": 55028, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "H1-DIA", "H1-DEPTH", "H1-POS", "H2-DIA", "H2-POS", "H-SPACING", "S1-HEIGHT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "G2-LEN", "G2-WID", "G2-DEPTH", "G-CONS"]}
  - {"id": "stepped-l2b.T5b.r1", "object": "stepped-l2b", "task": "T5b", "configuration": "D-up.A-left", "seed": 55029, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-DEPTH", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "C-FLAT", "C-DENT"]}
  - {"id": "cylinder-l1.T1a.r0", "object": "cylinder-l1", "task": "T1a", "configuration": "A-up", "seed": 56000, "required": ["H2-DIA", "H2-POS"]}
  - {"id": "cylinder-l1.T1b.r0", "object": "cylinder-l1", "task": "T1b", "configuration": "B-up", "seed": 56001, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "cylinder-l1.T2a.r0", "object": "cylinder-l1", "task": "T2a", "configuration": "A-up", "seed": 56002, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l1.T2b.r0", "object": "cylinder-l1", "task": "T2b", "configuration": "B-up", "seed": 56003, "required": ["A-FLAT"]}
  - {"id": "cylinder-l1.T3a.r0", "object": "cylinder-l1", "task": "T3a", "configuration": "A-up", "seed": 56004, "required": ["BC-SPACING", "H1-POS", "H3-POS"]}
  - {"id": "cylinder-l1.T3b.r0", "object": "cylinder-l1", "task": "T3b", "configuration": "B-up", "seed": 56005, "required": ["BORE-CONS", "CB1-ID", "CB2-ID"]}
  - {"id": "cylinder-l1.T4a.r0", "object": "cylinder-l1", "task": "T4a", "configuration": "A-up", "seed": 56006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING"]}
  - {"id": "cylinder-l1.T4b.r0", "object": "cylinder-l1", "task": "T4b", "configuration": "B-up", "seed": 56007, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l1.T5a.r0", "object": "cylinder-l1", "task": "T5a", "configuration": "A-up", "seed": 56008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT"]}
  - {"id": "cylinder-l1.T5b.r0", "object": "cylinder-l1", "task": "T5b", "configuration": "B-up", "seed": 56009, "required": ["CB1-ID", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "BORE-CONS"]}
  - {"id": "cylinder-l1.T1a.r1", "object": "cylinder-l1", "task": "T1a", "configuration": "B-up", "seed": 56020, "required": ["H2-DIA", "H2-POS"]}
  - {"id": "cylinder-l1.T1b.r1", "object": "cylinder-l1", "task": "T1b", "configuration": "A-up", "seed": 56021, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "cylinder-l1.T2a.r1", "object": "cylinder-l1", "task": "T2a", "configuration": "B-up", "seed": 56022, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l1.T2b.r1", "object": "cylinder-l1", "task": "T2b", "configuration": "A-up", "seed": 56023, "required": ["A-FLAT"]}
  - {"id": "cylinder-l1.T3a.r1", "object": "cylinder-l1", "task": "T3a", "configuration": "B-up", "seed": 56024, "required": ["BC-SPACING", "H1-POS", "H3-POS"]}
  - {"id": "cylinder-l1.T3b.r1", "object": "cylinder-l1", "task": "T3b", "configuration": "A-up", "seed": 56025, "required": ["BORE-CONS", "CB1-ID", "CB2-ID"]}
  - {"id": "cylinder-l1.T4a.r1", "object": "cylinder-l1", "task": "T4a", "configuration": "B-up", "seed": 56026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING"]}
  - {"id": "cylinder-l1.T4b.r1", "object": "cylinder-l1", "task": "T4b", "configuration": "A-up", "seed": 56027, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l1.T5a.r1", "object": "cylinder-l1", "task": "T5a", "configuration": "B-up", "seed": 56028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT"]}
  - {"id": "cylinder-l1.T5b.r1", "object": "cylinder-l1", "task": "T5b", "configuration": "A-up", "seed": 56029, "required": ["CB1-ID", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "BORE-CONS"]}
  - {"id": "cylinder-l2a.T1a.r0", "object": "cylinder-l2a", "task": "T1a", "configuration": "A-up", "seed": 57000, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "cylinder-l2a.T1b.r0", "object": "cylinder-l2a", "task": "T1b", "configuration": "B-up", "seed": 57001, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX"]}
  - {"id": "cylinder-l2a.T2a.r0", "object": "cylinder-l2a", "task": "T2a", "configuration": "A-up", "seed": 57002, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2a.T2b.r0", "object": "cylinder-l2a", "task": "T2b", "configuration": "B-up", "seed": 57003, "required": ["A-FLAT"]}
  - {"id": "cylinder-l2a.T3a.r0", "object": "cylinder-l2a", "task": "T3a", "configuration": "A-up", "seed": 57004, "required": ["BC-SPACING", "H1-POS", "H3-POS"]}
  - {"id": "cylinder-l2a.T3b.r0", "object": "cylinder-l2a", "task": "T3b", "configuration": "B-up", "seed": 57005, "required": ["BORE-CONS", "CB1-ID", "CB2-ID"]}
  - {"id": "cylinder-l2a.T4a.r0", "object": "cylinder-l2a", "task": "T4a", "configuration": "A-up", "seed": 57006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING"]}
  - {"id": "cylinder-l2a.T4b.r0", "object": "cylinder-l2a", "task": "T4b", "configuration": "B-up", "seed": 57007, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2a.T5a.r0", "object": "cylinder-l2a", "task": "T5a", "configuration": "A-up", "seed": 57008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT"]}
  - {"id": "cylinder-l2a.T5b.r0", "object": "cylinder-l2a", "task": "T5b", "configuration": "B-up", "seed": 57009, "required": ["CB1-ID", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "BORE-CONS"]}
  - {"id": "cylinder-l2a.T1a.r1", "object": "cylinder-l2a", "task": "T1a", "configuration": "B-up", "seed": 57020, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "cylinder-l2a.T1b.r1", "object": "cylinder-l2a", "task": "T1b", "configuration": "A-up", "seed": 57021, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX"]}
  - {"id": "cylinder-l2a.T2a.r1", "object": "cylinder-l2a", "task": "T2a", "configuration": "B-up", "seed": 57022, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2a.T2b.r1", "object": "cylinder-l2a", "task": "T2b", "configuration": "A-up", "seed": 57023, "required": ["A-FLAT"]}
  - {"id": "cylinder-l2a.T3a.r1", "object": "cylinder-l2a", "task": "T3a", "configuration": "B-up", "seed": 57024, "required": ["BC-SPACING", "H1-POS", "H3-POS"]}
  - {"id": "cylinder-l2a.T3b.r1", "object": "cylinder-l2a", "task": "T3b", "configuration": "A-up", "seed": 57025, "required": ["BORE-CONS", "CB1-ID", "CB2-ID"]}
  - {"id": "cylinder-l2a.T4a.r1", "object": "cylinder-l2a", "task": "T4a", "configuration": "B-up", "seed": 57026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING"]}
  - {"id": "cylinder-l2a.T4b.r1", "object": "cylinder-l2a", "task": "T4b", "configuration": "A-up", "seed": 57027, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2a.T5a.r1", "object": "cylinder-l2a", "task": "T5a", "configuration": "B-up", "seed": 57028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT"]}
  - {"id": "cylinder-l2a.T5b.r1", "object": "cylinder-l2a", "task": "T5b", "configuration": "A-up", "seed": 57029, "required": ["CB1-ID", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "BORE-CONS"]}
  - {"id": "cylinder-l2b.T1a.r0", "object": "cylinder-l2b", "task": "T1a", "configuration": "A-up", "seed": 58000, "required": ["H4-DIA", "H4-POS"]}
  - {"id": "cylinder-l2b.T1b.r0", "object": "cylinder-l2b", "task": "T1b", "configuration": "B-up", "seed": 58001, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT"]}
  - {"id": "cylinder-l2b.T2a.r0", "object": "cylinder-l2b", "task": "T2a", "configuration": "A-up", "seed": 58002, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2b.T2b.r0", "object": "cylinder-l2b", "task": "T2b", "configuration": "B-up", "seed": 58003, "required": ["A-FLAT"]}
  - {"id": "cylinder-l2b.T3a.r0", "object": "cylinder-l2b", "task": "T3a", "configuration": "A-up", "seed": 58004, "required": ["BC-SPACING", "H1-POS", "H3-POS"]}
  - {"id": "cylinder-l2b.T3b.r0", "object": "cylinder-l2b", "task": "T3b", "configuration": "B-up", "seed": 58005, "required": ["BORE-CONS", "CB1-ID", "CB2-ID"]}
  - {"id": "cylinder-l2b.T4a.r0", "object": "cylinder-l2b", "task": "T4a", "configuration": "A-up", "seed": 58006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING"]}
  - {"id": "cylinder-l2b.T4b.r0", "object": "cylinder-l2b", "task": "T4b", "configuration": "B-up", "seed": 58007, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2b.T5a.r0", "object": "cylinder-l2b", "task": "T5a", "configuration": "A-up", "seed": 58008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT"]}
  - {"id": "cylinder-l2b.T5b.r0", "object": "cylinder-l2b", "task": "T5b", "configuration": "B-up", "seed": 58009, "required": ["CB1-ID", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "BORE-CONS"]}
  - {"id": "cylinder-l2b.T1a.r1", "object": "cylinder-l2b", "task": "T1a", "configuration": "B-up", "seed": 58020, "required": ["H4-DIA", "H4-POS"]}
  - {"id": "cylinder-l2b.T1b.r1", "object": "cylinder-l2b", "task": "T1b", "configuration": "A-up", "seed": 58021, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT"]}
  - {"id": "cylinder-l2b.T2a.r1", "object": "cylinder-l2b", "task": "T2a", "configuration": "B-up", "seed": 58022, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2b.T2b.r1", "object": "cylinder-l2b", "task": "T2b", "configuration": "A-up", "seed": 58023, "required": ["A-FLAT"]}
  - {"id": "cylinder-l2b.T3a.r1", "object": "cylinder-l2b", "task": "T3a", "configuration": "B-up", "seed": 58024, "required": ["BC-SPACING", "H1-POS", "H3-POS"]}
  - {"id": "cylinder-l2b.T3b.r1", "object": "cylinder-l2b", "task": "T3b", "configuration": "A-up", "seed": 58025, "required": ["BORE-CONS", "CB1-ID", "CB2-ID"]}
  - {"id": "cylinder-l2b.T4a.r1", "object": "cylinder-l2b", "task": "T4a", "configuration": "B-up", "seed": 58026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING"]}
  - {"id": "cylinder-l2b.T4b.r1", "object": "cylinder-l2b", "task": "T4b", "configuration": "A-up", "seed": 58027, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT"]}
  - {"id": "cylinder-l2b.T5a.r1", "object": "cylinder-l2b", "task": "T5a", "configuration": "B-up", "seed": 58028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "BC-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT"]}
  - {"id": "cylinder-l2b.T5b.r1", "object": "cylinder-l2b", "task": "T5b", "configuration": "A-up", "seed": 58029, "required": ["CB1-ID", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT", "B-DENT", "BORE-CONS"]}
  - {"id": "bracket-l1.T1a.r0", "object": "bracket-l1", "task": "T1a", "configuration": "base-down", "seed": 59000, "required": ["H2-DIA", "H2-POS"]}
  - {"id": "bracket-l1.T1b.r0", "object": "bracket-l1", "task": "T1b", "configuration": "upright-down", "seed": 59001, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l1.T2a.r0", "object": "bracket-l1", "task": "T2a", "configuration": "base-down", "seed": 59002, "required": ["M-FLAT"]}
  - {"id": "bracket-l1.T2b.r0", "object": "bracket-l1", "task": "T2b", "configuration": "upright-down", "seed": 59003, "required": ["U-FLAT", "U-DENT"]}
  - {"id": "bracket-l1.T3a.r0", "object": "bracket-l1", "task": "T3a", "configuration": "base-down", "seed": 59004, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "bracket-l1.T3b.r0", "object": "bracket-l1", "task": "T3b", "configuration": "upright-down", "seed": 59005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "bracket-l1.T4a.r0", "object": "bracket-l1", "task": "T4a", "configuration": "base-down", "seed": 59006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT"]}
  - {"id": "bracket-l1.T4b.r0", "object": "bracket-l1", "task": "T4b", "configuration": "upright-down", "seed": 59007, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l1.T5a.r0", "object": "bracket-l1", "task": "T5a", "configuration": "base-down", "seed": 59008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l1.T5b.r0", "object": "bracket-l1", "task": "T5b", "configuration": "upright-down", "seed": 59009, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "bracket-l1.T1a.r1", "object": "bracket-l1", "task": "T1a", "configuration": "upright-down", "seed": 59020, "required": ["H2-DIA", "H2-POS"]}
  - {"id": "bracket-l1.T1b.r1", "object": "bracket-l1", "task": "T1b", "configuration": "base-down", "seed": 59021, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l1.T2a.r1", "object": "bracket-l1", "task": "T2a", "configuration": "upright-down", "seed": 59022, "required": ["M-FLAT"]}
  - {"id": "bracket-l1.T2b.r1", "object": "bracket-l1", "task": "T2b", "configuration": "base-down", "seed": 59023, "required": ["U-FLAT", "U-DENT"]}
  - {"id": "bracket-l1.T3a.r1", "object": "bracket-l1", "task": "T3a", "configuration": "upright-down", "seed": 59024, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "bracket-l1.T3b.r1", "object": "bracket-l1", "task": "T3b", "configuration": "base-down", "seed": 59025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "bracket-l1.T4a.r1", "object": "bracket-l1", "task": "T4a", "configuration": "upright-down", "seed": 59026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT"]}
  - {"id": "bracket-l1.T4b.r1", "object": "bracket-l1", "task": "T4b", "configuration": "base-down", "seed": 59027, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l1.T5a.r1", "object": "bracket-l1", "task": "T5a", "configuration": "upright-down", "seed": 59028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l1.T5b.r1", "object": "bracket-l1", "task": "T5b", "configuration": "base-down", "seed": 59029, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "bracket-l2a.T1a.r0", "object": "bracket-l2a", "task": "T1a", "configuration": "base-down", "seed": 60000, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "bracket-l2a.T1b.r0", "object": "bracket-l2a", "task": "T1b", "configuration": "upright-down", "seed": 60001, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS"]}
  - {"id": "bracket-l2a.T2a.r0", "object": "bracket-l2a", "task": "T2a", "configuration": "base-down", "seed": 60002, "required": ["M-FLAT"]}
  - {"id": "bracket-l2a.T2b.r0", "object": "bracket-l2a", "task": "T2b", "configuration": "upright-down", "seed": 60003, "required": ["U-FLAT", "U-DENT"]}
  - {"id": "bracket-l2a.T3a.r0", "object": "bracket-l2a", "task": "T3a", "configuration": "base-down", "seed": 60004, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "bracket-l2a.T3b.r0", "object": "bracket-l2a", "task": "T3b", "configuration": "upright-down", "seed": 60005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "bracket-l2a.T4a.r0", "object": "bracket-l2a", "task": "T4a", "configuration": "base-down", "seed": 60006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING"]}
  - {"id": "bracket-l2a.T4b.r0", "object": "bracket-l2a", "task": "T4b", "configuration": "upright-down", "seed": 60007, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2a.T5a.r0", "object": "bracket-l2a", "task": "T5a", "configuration": "base-down", "seed": 60008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2a.T5b.r0", "object": "bracket-l2a", "task": "T5b", "configuration": "upright-down", "seed": 60009, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "bracket-l2a.T1a.r1", "object": "bracket-l2a", "task": "T1a", "configuration": "upright-down", "seed": 60020, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "bracket-l2a.T1b.r1", "object": "bracket-l2a", "task": "T1b", "configuration": "base-down", "seed": 60021, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS"]}
  - {"id": "bracket-l2a.T2a.r1", "object": "bracket-l2a", "task": "T2a", "configuration": "upright-down", "seed": 60022, "required": ["M-FLAT"]}
  - {"id": "bracket-l2a.T2b.r1", "object": "bracket-l2a", "task": "T2b", "configuration": "base-down", "seed": 60023, "required": ["U-FLAT", "U-DENT"]}
  - {"id": "bracket-l2a.T3a.r1", "object": "bracket-l2a", "task": "T3a", "configuration": "upright-down", "seed": 60024, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "bracket-l2a.T3b.r1", "object": "bracket-l2a", "task": "T3b", "configuration": "base-down", "seed": 60025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "bracket-l2a.T4a.r1", "object": "bracket-l2a", "task": "T4a", "configuration": "upright-down", "seed": 60026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING"]}
  - {"id": "bracket-l2a.T4b.r1", "object": "bracket-l2a", "task": "T4b", "configuration": "base-down", "seed": 60027, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2a.T5a.r1", "object": "bracket-l2a", "task": "T5a", "configuration": "upright-down", "seed": 60028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2a.T5b.r1", "object": "bracket-l2a", "task": "T5b", "configuration": "base-down", "seed": 60029, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "bracket-l2b.T1a.r0", "object": "bracket-l2b", "task": "T1a", "configuration": "base-down", "seed": 61000, "required": ["H1-DIA", "H1-POS"]}
  - {"id": "bracket-l2b.T1b.r0", "object": "bracket-l2b", "task": "T1b", "configuration": "upright-down", "seed": 61001, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "bracket-l2b.T2a.r0", "object": "bracket-l2b", "task": "T2a", "configuration": "base-down", "seed": 61002, "required": ["M-FLAT"]}
  - {"id": "bracket-l2b.T2b.r0", "object": "bracket-l2b", "task": "T2b", "configuration": "upright-down", "seed": 61003, "required": ["U-FLAT", "U-DENT"]}
  - {"id": "bracket-l2b.T3a.r0", "object": "bracket-l2b", "task": "T3a", "configuration": "base-down", "seed": 61004, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "bracket-l2b.T3b.r0", "object": "bracket-l2b", "task": "T3b", "configuration": "upright-down", "seed": 61005, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "bracket-l2b.T4a.r0", "object": "bracket-l2b", "task": "T4a", "configuration": "base-down", "seed": 61006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT"]}
  - {"id": "bracket-l2b.T4b.r0", "object": "bracket-l2b", "task": "T4b", "configuration": "upright-down", "seed": 61007, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2b.T5a.r0", "object": "bracket-l2b", "task": "T5a", "configuration": "base-down", "seed": 61008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2b.T5b.r0", "object": "bracket-l2b", "task": "T5b", "configuration": "upright-down", "seed": 61009, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "bracket-l2b.T1a.r1", "object": "bracket-l2b", "task": "T1a", "configuration": "upright-down", "seed": 61020, "required": ["H1-DIA", "H1-POS"]}
  - {"id": "bracket-l2b.T1b.r1", "object": "bracket-l2b", "task": "T1b", "configuration": "base-down", "seed": 61021, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "bracket-l2b.T2a.r1", "object": "bracket-l2b", "task": "T2a", "configuration": "upright-down", "seed": 61022, "required": ["M-FLAT"]}
  - {"id": "bracket-l2b.T2b.r1", "object": "bracket-l2b", "task": "T2b", "configuration": "base-down", "seed": 61023, "required": ["U-FLAT", "U-DENT"]}
  - {"id": "bracket-l2b.T3a.r1", "object": "bracket-l2b", "task": "T3a", "configuration": "upright-down", "seed": 61024, "required": ["H1-POS", "H2-POS", "H-SPACING"]}
  - {"id": "bracket-l2b.T3b.r1", "object": "bracket-l2b", "task": "T3b", "configuration": "base-down", "seed": 61025, "required": ["CB1-SEAT", "CB2-SEAT", "CB-CONS"]}
  - {"id": "bracket-l2b.T4a.r1", "object": "bracket-l2b", "task": "T4a", "configuration": "upright-down", "seed": 61026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT"]}
  - {"id": "bracket-l2b.T4b.r1", "object": "bracket-l2b", "task": "T4b", "configuration": "base-down", "seed": 61027, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2b.T5a.r1", "object": "bracket-l2b", "task": "T5a", "configuration": "upright-down", "seed": 61028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "M-FLAT", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "bracket-l2b.T5b.r1", "object": "bracket-l2b", "task": "T5b", "configuration": "base-down", "seed": 61029, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "H-SPACING", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "CB-CONS"]}
  - {"id": "cnc-flange.T1a.r0", "object": "cnc-flange", "task": "T1a", "configuration": "A-up", "seed": 62000, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "cnc-flange.T1b.r0", "object": "cnc-flange", "task": "T1b", "configuration": "B-up", "seed": 62001, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "cnc-flange.T2a.r0", "object": "cnc-flange", "task": "T2a", "configuration": "A-up", "seed": 62002, "required": ["A-FLAT", "A-DENT"]}
  - {"id": "cnc-flange.T2b.r0", "object": "cnc-flange", "task": "T2b", "configuration": "B-up", "seed": 62003, "required": ["B-FLAT"]}
  - {"id": "cnc-flange.T3a.r0", "object": "cnc-flange", "task": "T3a", "configuration": "A-up", "seed": 62004, "required": ["H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H13", "S-H24"]}
  - {"id": "cnc-flange.T3b.r0", "object": "cnc-flange", "task": "T3b", "configuration": "B-up", "seed": 62005, "required": ["CB1-ID", "CB2-ID", "BORE-CONS"]}
  - {"id": "cnc-flange.T4a.r0", "object": "cnc-flange", "task": "T4a", "configuration": "A-up", "seed": 62006, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H13", "S-H24", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT", "A-DENT"]}
  - {"id": "cnc-flange.T4b.r0", "object": "cnc-flange", "task": "T4b", "configuration": "B-up", "seed": 62007, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT"]}
  - {"id": "cnc-flange.T5a.r0", "object": "cnc-flange", "task": "T5a", "configuration": "A-up", "seed": 62008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H13", "S-H24", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT", "A-DENT", "CB2-ID", "BORE-CONS"]}
  - {"id": "cnc-flange.T5b.r0", "object": "cnc-flange", "task": "T5b", "configuration": "B-up", "seed": 62009, "required": ["A-FLAT", "A-DENT", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "P1-DIA", "P2-DIA", "P-CONS", "B-FLAT"]}
  - {"id": "cnc-flange.T1a.r1", "object": "cnc-flange", "task": "T1a", "configuration": "B-up", "seed": 62020, "required": ["H3-DIA", "H3-POS"]}
  - {"id": "cnc-flange.T1b.r1", "object": "cnc-flange", "task": "T1b", "configuration": "A-up", "seed": 62021, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR"]}
  - {"id": "cnc-flange.T2a.r1", "object": "cnc-flange", "task": "T2a", "configuration": "B-up", "seed": 62022, "required": ["A-FLAT", "A-DENT"]}
  - {"id": "cnc-flange.T2b.r1", "object": "cnc-flange", "task": "T2b", "configuration": "A-up", "seed": 62023, "required": ["B-FLAT"]}
  - {"id": "cnc-flange.T3a.r1", "object": "cnc-flange", "task": "T3a", "configuration": "B-up", "seed": 62024, "required": ["H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H13", "S-H24"]}
  - {"id": "cnc-flange.T3b.r1", "object": "cnc-flange", "task": "T3b", "configuration": "A-up", "seed": 62025, "required": ["CB1-ID", "CB2-ID", "BORE-CONS"]}
  - {"id": "cnc-flange.T4a.r1", "object": "cnc-flange", "task": "T4a", "configuration": "B-up", "seed": 62026, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H13", "S-H24", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT", "A-DENT"]}
  - {"id": "cnc-flange.T4b.r1", "object": "cnc-flange", "task": "T4b", "configuration": "A-up", "seed": 62027, "required": ["CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "B-FLAT"]}
  - {"id": "cnc-flange.T5a.r1", "object": "cnc-flange", "task": "T5a", "configuration": "B-up", "seed": 62028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H13", "S-H24", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "A-FLAT", "A-DENT", "CB2-ID", "BORE-CONS"]}
  - {"id": "cnc-flange.T5b.r1", "object": "cnc-flange", "task": "T5b", "configuration": "A-up", "seed": 62029, "required": ["A-FLAT", "A-DENT", "CB2-OD", "CB2-ID", "CB2-SEAT", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "P1-DIA", "P2-DIA", "P-CONS", "B-FLAT"]}
  - {"id": "cnc-manifold.T1a.r0", "object": "cnc-manifold", "task": "T1a", "configuration": "A-up.E-left", "seed": 63000, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "cnc-manifold.T1b.r0", "object": "cnc-manifold", "task": "T1b", "configuration": "C-up.F-left", "seed": 63001, "required": ["S1-HEIGHT"]}
  - {"id": "cnc-manifold.T2a.r0", "object": "cnc-manifold", "task": "T2a", "configuration": "D-up.A-left", "seed": 63002, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cnc-manifold.T2b.r0", "object": "cnc-manifold", "task": "T2b", "configuration": "E-up.B-left", "seed": 63003, "required": ["A-FLAT"]}
  - {"id": "cnc-manifold.T3a.r0", "object": "cnc-manifold", "task": "T3a", "configuration": "F-up.C-left", "seed": 63004, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "cnc-manifold.T3b.r0", "object": "cnc-manifold", "task": "T3b", "configuration": "A-up.E-left", "seed": 63005, "required": ["CB1-ID", "CB2-ID", "PORT-CONS"]}
  - {"id": "cnc-manifold.T4a.r0", "object": "cnc-manifold", "task": "T4a", "configuration": "C-up.F-left", "seed": 63006, "required": ["S1-HEIGHT", "CB3-OD", "CB3-ID", "CB3-SEAT", "CB3-POS", "CB4-OD", "CB4-ID", "CB4-SEAT", "CB4-POS", "CB-CONS", "H5-DIA", "H5-POS"]}
  - {"id": "cnc-manifold.T4b.r0", "object": "cnc-manifold", "task": "T4b", "configuration": "D-up.A-left", "seed": 63007, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "B-FLAT", "B-DENT"]}
  - {"id": "cnc-manifold.T5a.r0", "object": "cnc-manifold", "task": "T5a", "configuration": "E-up.B-left", "seed": 63008, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "A-FLAT", "S1-HEIGHT", "CB3-OD", "CB3-ID", "CB3-SEAT", "CB3-POS", "CB4-OD", "CB4-ID", "CB4-SEAT", "CB4-POS", "CB-CONS", "H5-DIA", "H5-POS"]}
  - {"id": "cnc-manifold.T5b.r0", "object": "cnc-manifold", "task": "T5b", "configuration": "F-up.C-left", "seed": 63009, "required": ["CB1-ID", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "B-FLAT", "B-DENT", "PORT-CONS"]}
  - {"id": "cnc-manifold.T1a.r1", "object": "cnc-manifold", "task": "T1a", "configuration": "C-up.F-left", "seed": 63020, "required": ["CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS"]}
  - {"id": "cnc-manifold.T1b.r1", "object": "cnc-manifold", "task": "T1b", "configuration": "D-up.A-left", "seed": 63021, "required": ["S1-HEIGHT"]}
  - {"id": "cnc-manifold.T2a.r1", "object": "cnc-manifold", "task": "T2a", "configuration": "E-up.B-left", "seed": 63022, "required": ["B-FLAT", "B-DENT"]}
  - {"id": "cnc-manifold.T2b.r1", "object": "cnc-manifold", "task": "T2b", "configuration": "F-up.C-left", "seed": 63023, "required": ["A-FLAT"]}
  - {"id": "cnc-manifold.T3a.r1", "object": "cnc-manifold", "task": "T3a", "configuration": "A-up.E-left", "seed": 63024, "required": ["H1-POS", "H2-POS", "H3-POS", "S-H12", "S-H23"]}
  - {"id": "cnc-manifold.T3b.r1", "object": "cnc-manifold", "task": "T3b", "configuration": "C-up.F-left", "seed": 63025, "required": ["CB1-ID", "CB2-ID", "PORT-CONS"]}
  - {"id": "cnc-manifold.T4a.r1", "object": "cnc-manifold", "task": "T4a", "configuration": "D-up.A-left", "seed": 63026, "required": ["S1-HEIGHT", "CB3-OD", "CB3-ID", "CB3-SEAT", "CB3-POS", "CB4-OD", "CB4-ID", "CB4-SEAT", "CB4-POS", "CB-CONS", "H5-DIA", "H5-POS"]}
  - {"id": "cnc-manifold.T4b.r1", "object": "cnc-manifold", "task": "T4b", "configuration": "E-up.B-left", "seed": 63027, "required": ["G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "B-FLAT", "B-DENT"]}
  - {"id": "cnc-manifold.T5a.r1", "object": "cnc-manifold", "task": "T5a", "configuration": "F-up.C-left", "seed": 63028, "required": ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23", "CB1-OD", "CB1-ID", "CB1-SEAT", "CB1-COAX", "CB1-POS", "A-FLAT", "S1-HEIGHT", "CB3-OD", "CB3-ID", "CB3-SEAT", "CB3-POS", "CB4-OD", "CB4-ID", "CB4-SEAT", "CB4-POS", "CB-CONS", "H5-DIA", "H5-POS"]}
  - {"id": "cnc-manifold.T5b.r1", "object": "cnc-manifold", "task": "T5b", "configuration": "A-up.E-left", "seed": 63029, "required": ["CB1-ID", "G1-LEN", "G1-WID", "G1-DEPTH", "G1-PAR", "CB2-OD", "CB2-ID", "CB2-SEAT", "CB2-POS", "B-FLAT", "B-DENT", "PORT-CONS"]}
