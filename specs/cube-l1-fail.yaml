# Cube L1, matched FAIL specification: identical to cube-l1.yaml except that the four bolt-hole
# diameter tolerances are tightened from ±0.050 to ±0.015 mm. The conforming specimen (H4 as built
# 6.032 mm) passes cube-l1 and must fail this one: the pair moves one task-relevant boundary.
schema: frame-spec/1
id: cube-l1-fail
title: Cube L1, FAIL variant (bolt-hole diameter tolerance tightened to ±0.015 mm)
family: cube
units: mm

concepts:
  - {id: hole_1, kind: feature, name: bolt hole 1, aliases: [hole 1, H1], requirements: [H1-DIA, H1-POS]}
  - {id: hole_2, kind: feature, name: bolt hole 2, aliases: [hole 2, H2], requirements: [H2-DIA, H2-POS]}
  - {id: hole_3, kind: feature, name: bolt hole 3, aliases: [hole 3, H3], requirements: [H3-DIA, H3-POS]}
  - {id: hole_4, kind: feature, name: bolt hole 4, aliases: [hole 4, H4], requirements: [H4-DIA, H4-POS]}
  - {id: bore, kind: feature, name: locating bore, aliases: [blind hole, pin bore, bore, H5], requirements: [H5-DIA, H5-DEPTH]}
  - {id: bolt_pattern, kind: group, name: bolt pattern, aliases: [bolt holes, mounting holes, hole pattern], includes: [hole_1, hole_2, hole_3, hole_4]}
  - {id: mounting_face, kind: region, name: mounting face, aliases: [face A, mounting surface], requirements: [A-FLAT]}
  - {id: locating_face, kind: region, name: locating face, aliases: [face B, locating surface], requirements: [B-FLAT]}
  - {id: assembly_ready, kind: function, name: ready for assembly, aliases: [assembly readiness, ready to assemble, fit for assembly], includes: [bolt_pattern, mounting_face, bore]}
  - {id: full_conformance, kind: function, name: full conformance, aliases: [full inspection, all requirements, complete inspection], includes: [assembly_ready, locating_face]}

regions:
  - {id: face_A, description: square face with four holes in a square bolt pattern, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 4}, layout: square_pattern}}
  - {id: face_B, description: square face with one large bore at its centre, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 1}, layout: central_bore}}
  - {id: face_C, description: square face with one small marker hole near a corner, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 1}, layout: corner_marker}}
  - {id: face_D, description: square face with two small marker holes, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 2}, layout: marker_pair}}
  - {id: face_E, description: square face with three small marker holes in a row, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 3}, layout: marker_row}}
  - {id: face_F, description: plain square face without features, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {}, layout: plain}}

features:
  - {id: H1, type: hole, region: face_A, center_u_mm: 8, center_v_mm: 8, diameter_mm: 6, depth_mm: 10}
  - {id: H2, type: hole, region: face_A, center_u_mm: 32, center_v_mm: 8, diameter_mm: 6, depth_mm: 10}
  - {id: H3, type: hole, region: face_A, center_u_mm: 32, center_v_mm: 32, diameter_mm: 6, depth_mm: 10}
  - {id: H4, type: hole, region: face_A, center_u_mm: 8, center_v_mm: 32, diameter_mm: 6, depth_mm: 10}
  - {id: H5, type: hole, region: face_B, center_u_mm: 20, center_v_mm: 20, diameter_mm: 8, depth_mm: 6}
  - {id: M1, type: hole, region: face_C, center_u_mm: 6, center_v_mm: 34, diameter_mm: 3, depth_mm: 2}
  - {id: M2, type: hole, region: face_D, center_u_mm: 12, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}
  - {id: M3, type: hole, region: face_D, center_u_mm: 28, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}
  - {id: M4, type: hole, region: face_E, center_u_mm: 10, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}
  - {id: M5, type: hole, region: face_E, center_u_mm: 20, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}
  - {id: M6, type: hole, region: face_E, center_u_mm: 30, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}

datums:
  - {id: A, primitive: plane, region: face_A}
  - {id: B, primitive: edge, region: face_A, edge: v_min}
  - {id: C, primitive: edge, region: face_A, edge: u_min}
  - {id: D, primitive: plane, region: face_B}
  - {id: E, primitive: edge, region: face_B, edge: v_min}
  - {id: F, primitive: edge, region: face_B, edge: u_min}

requirements:
  - {id: H1-DIA, characteristic: diameter, region: face_A, feature: H1, nominal_mm: 6.0, tolerance_mm: 0.015, datums: [A]}
  - {id: H2-DIA, characteristic: diameter, region: face_A, feature: H2, nominal_mm: 6.0, tolerance_mm: 0.015, datums: [A]}
  - {id: H3-DIA, characteristic: diameter, region: face_A, feature: H3, nominal_mm: 6.0, tolerance_mm: 0.015, datums: [A]}
  - {id: H4-DIA, characteristic: diameter, region: face_A, feature: H4, nominal_mm: 6.0, tolerance_mm: 0.015, datums: [A]}
  - {id: H1-POS, characteristic: true_position, region: face_A, feature: H1, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: H2-POS, characteristic: true_position, region: face_A, feature: H2, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: H3-POS, characteristic: true_position, region: face_A, feature: H3, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: H4-POS, characteristic: true_position, region: face_A, feature: H4, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: A-FLAT, characteristic: flatness, region: face_A, upper_limit_mm: 0.03, datums: [A]}
  - {id: H5-DIA, characteristic: diameter, region: face_B, feature: H5, nominal_mm: 8.0, tolerance_mm: 0.05, datums: [D]}
  - {id: H5-DEPTH, characteristic: depth, region: face_B, feature: H5, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [D]}
  - {id: B-FLAT, characteristic: flatness, region: face_B, upper_limit_mm: 0.03, datums: [D]}

verdict_rule: {type: all_conform}

presentation:
  slots: [up, down, north, south, east, west]
  scan_slots: [up]
  looks:
    - {id: look_top, target_slots: [up], weight: 1.0}
    - {id: look_left, target_slots: [west], weight: 0.8}
    - {id: look_front, target_slots: [south], weight: 0.8}
  skills:
    - {id: flip_backward, prompt: flip the cube backward so its front face comes up, moves: {up: north, north: down, down: south, south: up, east: east, west: west}}
    - {id: flip_right, prompt: flip the cube to the right so its left face comes up, moves: {up: east, east: down, down: west, west: up, north: north, south: south}}
  configurations:
    - id: A-up.E-left
      assignment: {up: face_A, down: face_F, north: face_D, south: face_B, east: face_C, west: face_E}
    - id: B-up.E-left
      assignment: {up: face_B, down: face_D, north: face_A, south: face_F, east: face_C, west: face_E}
    - id: E-up.F-left
      assignment: {up: face_E, down: face_C, north: face_D, south: face_B, east: face_A, west: face_F}
    - id: F-up.E-left
      assignment: {up: face_F, down: face_A, north: face_B, south: face_D, east: face_C, west: face_E}
    - id: E-up.D-left
      assignment: {up: face_E, down: face_C, north: face_A, south: face_F, east: face_B, west: face_D}
    - id: B-up.F-left
      assignment: {up: face_B, down: face_D, north: face_E, south: face_C, east: face_A, west: face_F}
    - id: F-up.C-left
      assignment: {up: face_F, down: face_A, north: face_D, south: face_B, east: face_E, west: face_C}
    - id: D-up.E-left
      assignment: {up: face_D, down: face_B, north: face_F, south: face_A, east: face_C, west: face_E}
    - id: E-up.A-left
      assignment: {up: face_E, down: face_C, north: face_B, south: face_D, east: face_F, west: face_A}
    - id: F-up.D-left
      assignment: {up: face_F, down: face_A, north: face_E, south: face_C, east: face_B, west: face_D}
    - id: D-up.C-left
      assignment: {up: face_D, down: face_B, north: face_A, south: face_F, east: face_E, west: face_C}
    - id: C-up.F-left
      assignment: {up: face_C, down: face_E, north: face_B, south: face_D, east: face_A, west: face_F}
    - id: B-up.C-left
      assignment: {up: face_B, down: face_D, north: face_F, south: face_A, east: face_E, west: face_C}
    - id: C-up.A-left
      assignment: {up: face_C, down: face_E, north: face_D, south: face_B, east: face_F, west: face_A}
    - id: E-up.B-left
      assignment: {up: face_E, down: face_C, north: face_F, south: face_A, east: face_D, west: face_B}
    - id: D-up.A-left
      assignment: {up: face_D, down: face_B, north: face_E, south: face_C, east: face_F, west: face_A}
    - id: A-up.C-left
      assignment: {up: face_A, down: face_F, north: face_B, south: face_D, east: face_E, west: face_C}
    - id: C-up.D-left
      assignment: {up: face_C, down: face_E, north: face_F, south: face_A, east: face_B, west: face_D}
    - id: C-up.B-left
      assignment: {up: face_C, down: face_E, north: face_A, south: face_F, east: face_D, west: face_B}
    - id: D-up.F-left
      assignment: {up: face_D, down: face_B, north: face_C, south: face_E, east: face_A, west: face_F}
    - id: B-up.A-left
      assignment: {up: face_B, down: face_D, north: face_C, south: face_E, east: face_F, west: face_A}
    - id: A-up.B-left
      assignment: {up: face_A, down: face_F, north: face_E, south: face_C, east: face_D, west: face_B}
    - id: A-up.D-left
      assignment: {up: face_A, down: face_F, north: face_C, south: face_E, east: face_B, west: face_D}
    - id: F-up.B-left
      assignment: {up: face_F, down: face_A, north: face_C, south: face_E, east: face_D, west: face_B}
