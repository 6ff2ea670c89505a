# Stepped block L1: a 50 x 40 x 30 mm block whose top face (face_A) steps down 5 mm beyond
# u = 36 mm (the lower tread at its +x end). The higher tread carries the fastening interface
# (two counterbores) and two locating holes; the z-window example of the paper: a counterbore on
# the high tread needs a narrow Z range, the step height needs both levels. face_B (front,
# 50 x 30) is the guide face with two parallel guide grooves; face_C (-x end, 40 x 30) is the
# plain sealing face (flatness, dents). The other faces carry non-inspected marker holes so that a
# camera can tell them apart: face_D (back) three in a row, face_E (+x end under the lower tread,
# 40 x 25) two, face_F (bottom, never up: the block does not stand on its stepped face) four
# tapped holes. L1: every face looks clearly different.
# Region frames: (u, v) in mm from the face's datum corner, w outward; face_A's u runs along x
# from the face_C end, so the datum edges B (v_min) and C (u_min) lie on the higher host.
schema: frame-spec/1
id: stepped-l1
title: Stepped block L1 with fastening counterbores, locating holes, guide grooves and sealing face
family: stepped_block
units: mm

concepts:
  - {id: cbore_1, kind: feature, name: counterbore 1, aliases: [CB1, first counterbore], requirements: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS]}
  - {id: cbore_2, kind: feature, name: counterbore 2, aliases: [CB2, second counterbore], requirements: [CB2-OD, CB2-ID, CB2-SEAT, CB2-POS]}
  - {id: hole_1, kind: feature, name: locating hole 1, aliases: [H1], requirements: [H1-DIA, H1-DEPTH, H1-POS]}
  - {id: hole_2, kind: feature, name: locating hole 2, aliases: [H2], requirements: [H2-DIA, H2-POS]}
  - {id: step, kind: feature, name: step, aliases: [step height, riser, shoulder, S1], requirements: [S1-HEIGHT]}
  - {id: groove_1, kind: feature, name: guide groove 1, aliases: [G1], requirements: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]}
  - {id: groove_2, kind: feature, name: guide groove 2, aliases: [G2], requirements: [G2-LEN, G2-WID, G2-DEPTH]}
  - {id: pin_spacing, kind: group, name: pin spacing, aliases: [locating hole spacing, hole spacing], requirements: [H-SPACING]}
  - {id: seat_consistency, kind: group, name: seat consistency, aliases: [seat depth consistency, consistent seats], requirements: [CB-CONS]}
  - {id: fastening, kind: group, name: fastening interface, aliases: [screw seats, counterbore pair, fastening], includes: [cbore_1, cbore_2, seat_consistency]}
  - {id: locating_pattern, kind: group, name: locating pattern, aliases: [locating pair, pin pattern], includes: [hole_1, hole_2, pin_spacing]}
  - {id: guideway, kind: group, name: guideway, aliases: [guide interface, groove pair, slide interface], includes: [groove_1, groove_2], requirements: [G-CONS]}
  - {id: guide_face, kind: region, name: guide face, aliases: [face B, guide surface, bearing surface], requirements: [B-FLAT]}
  - {id: seal_face, kind: region, name: sealing face, aliases: [face C, sealing surface, seal face], requirements: [C-FLAT, C-DENT]}
  - {id: assembly_ready, kind: function, name: ready for assembly, aliases: [assembly readiness, ready to assemble, fit for assembly], includes: [fastening, locating_pattern, step, guideway]}
  - {id: seal_ready, kind: function, name: will it seal, aliases: [seal tight, leak tight, sealing function], includes: [seal_face, fastening]}
  - {id: full_conformance, kind: function, name: full conformance, aliases: [full inspection, all requirements, complete inspection], includes: [assembly_ready, seal_ready, guide_face]}

regions:
  - {id: face_A, description: stepped top face with two counterbores and two holes on the high tread, size_u_mm: 50, size_v_mm: 40, height_mm: 30, signature: {features: {step: 1, counterbore: 2, hole: 2}, layout: stepped}}
  - {id: face_B, description: long side face with two parallel guide grooves, size_u_mm: 50, size_v_mm: 30, height_mm: 40, signature: {features: {groove: 2}, layout: parallel_pair}}
  - {id: face_C, description: plain end face (sealing face), size_u_mm: 40, size_v_mm: 30, height_mm: 50, signature: {features: {}, layout: plain}}
  - {id: face_D, description: long side face with three small marker holes in a row, size_u_mm: 50, size_v_mm: 30, height_mm: 40, signature: {features: {hole: 3}, layout: marker_row}}
  - {id: face_E, description: low end face under the lower tread with two marker holes, size_u_mm: 40, size_v_mm: 25, height_mm: 50, signature: {features: {hole: 2}, layout: marker_pair}}
  - {id: face_F, description: bottom face with four tapped holes in a square, size_u_mm: 50, size_v_mm: 40, height_mm: 30, signature: {features: {hole: 4}, layout: square_pattern}}

features:
  - {id: S1, type: step, region: face_A, axis: u, boundary_mm: 36, height_mm: 5}
  - {id: CB1, type: counterbore, region: face_A, center_u_mm: 10, center_v_mm: 12, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6, depth_mm: 9}
  - {id: CB2, type: counterbore, region: face_A, center_u_mm: 26, center_v_mm: 12, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: H1, type: hole, region: face_A, center_u_mm: 10, center_v_mm: 30, diameter_mm: 6, depth_mm: 6}
  - {id: H2, type: hole, region: face_A, center_u_mm: 26, center_v_mm: 30, diameter_mm: 6, depth_mm: 6}
  - {id: G1, type: groove, region: face_B, center_u_mm: 20, center_v_mm: 9, length_mm: 24, width_mm: 4, depth_mm: 2, angle_deg: 0}
  - {id: G2, type: groove, region: face_B, center_u_mm: 20, center_v_mm: 21, length_mm: 24, width_mm: 4, depth_mm: 2, angle_deg: 0}
  - {id: M1, type: hole, region: face_D, center_u_mm: 15, center_v_mm: 15, diameter_mm: 3, depth_mm: 2}
  - {id: M2, type: hole, region: face_D, center_u_mm: 25, center_v_mm: 15, diameter_mm: 3, depth_mm: 2}
  - {id: M3, type: hole, region: face_D, center_u_mm: 35, center_v_mm: 15, diameter_mm: 3, depth_mm: 2}
  - {id: M4, type: hole, region: face_E, center_u_mm: 12, center_v_mm: 12, diameter_mm: 3, depth_mm: 2}
  - {id: M5, type: hole, region: face_E, center_u_mm: 28, center_v_mm: 12, diameter_mm: 3, depth_mm: 2}
  - {id: T1, type: hole, region: face_F, center_u_mm: 8, center_v_mm: 8, diameter_mm: 5, depth_mm: 8}
  - {id: T2, type: hole, region: face_F, center_u_mm: 42, center_v_mm: 8, diameter_mm: 5, depth_mm: 8}
  - {id: T3, type: hole, region: face_F, center_u_mm: 42, center_v_mm: 32, diameter_mm: 5, depth_mm: 8}
  - {id: T4, type: hole, region: face_F, center_u_mm: 8, center_v_mm: 32, diameter_mm: 5, depth_mm: 8}

datums:
  - {id: A, primitive: plane, region: face_A}
  - {id: B, primitive: edge, region: face_A, edge: v_min}
  - {id: C, primitive: edge, region: face_A, edge: u_min}
  - {id: D, primitive: plane, region: face_B}
  - {id: E, primitive: plane, region: face_C}

requirements:
  - {id: CB1-OD, characteristic: outer_diameter, region: face_A, feature: CB1, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-ID, characteristic: inner_diameter, region: face_A, feature: CB1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-SEAT, characteristic: seat_depth, region: face_A, feature: CB1, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-DEPTH, characteristic: inner_depth, region: face_A, feature: CB1, nominal_mm: 9.0, tolerance_mm: 0.1, datums: [A]}
  - {id: CB1-COAX, characteristic: coaxiality, region: face_A, feature: CB1, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: CB1-POS, characteristic: true_position, region: face_A, feature: CB1, upper_limit_mm: 0.15, datums: [A, B, C]}
  - {id: CB2-OD, characteristic: outer_diameter, region: face_A, feature: CB2, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB2-ID, characteristic: inner_diameter, region: face_A, feature: CB2, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB2-SEAT, characteristic: seat_depth, region: face_A, feature: CB2, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB2-POS, characteristic: true_position, region: face_A, feature: CB2, upper_limit_mm: 0.15, datums: [A, B, C]}
  - {id: CB-CONS, characteristic: consistency, relates: [CB1-SEAT, CB2-SEAT], upper_limit_mm: 0.05}
  - {id: H1-DIA, characteristic: diameter, region: face_A, feature: H1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: H1-DEPTH, characteristic: depth, region: face_A, feature: H1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: H1-POS, characteristic: true_position, region: face_A, feature: H1, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: H2-DIA, characteristic: diameter, region: face_A, feature: H2, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: H2-POS, characteristic: true_position, region: face_A, feature: H2, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: H-SPACING, characteristic: spacing, relates: [H1-POS, H2-POS], nominal_mm: 16.0, tolerance_mm: 0.1}
  - {id: S1-HEIGHT, characteristic: step_height, region: face_A, feature: S1, nominal_mm: 5.0, tolerance_mm: 0.05, datums: [A]}
  - {id: G1-LEN, characteristic: groove_length, region: face_B, feature: G1, nominal_mm: 24.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-WID, characteristic: groove_width, region: face_B, feature: G1, nominal_mm: 4.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-DEPTH, characteristic: groove_depth, region: face_B, feature: G1, nominal_mm: 2.0, tolerance_mm: 0.05, datums: [D]}
  - {id: G1-PAR, characteristic: parallelism, region: face_B, feature: G1, upper_limit_mm: 0.05, datums: [D]}
  - {id: G2-LEN, characteristic: groove_length, region: face_B, feature: G2, nominal_mm: 24.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G2-WID, characteristic: groove_width, region: face_B, feature: G2, nominal_mm: 4.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G2-DEPTH, characteristic: groove_depth, region: face_B, feature: G2, nominal_mm: 2.0, tolerance_mm: 0.05, datums: [D]}
  - {id: G-CONS, characteristic: consistency, relates: [G1-WID, G2-WID], upper_limit_mm: 0.05}
  - {id: B-FLAT, characteristic: flatness, region: face_B, upper_limit_mm: 0.04, datums: [D]}
  - {id: C-FLAT, characteristic: flatness, region: face_C, upper_limit_mm: 0.04, datums: [E]}
  - {id: C-DENT, characteristic: defect_depth, region: face_C, upper_limit_mm: 0.15, datums: [E]}

verdict_rule: {type: all_conform}

presentation:
  slots: [up, down, north, south, east, west]
  scan_slots: [up]
  looks:
    - {id: look_top, target_slots: [up], weight: 1.0}
    - {id: look_left, target_slots: [west], weight: 0.8}
    - {id: look_front, target_slots: [south], weight: 0.8}
    - {id: look_right, target_slots: [east], weight: 0.8}
  skills:
    - {id: flip_backward, prompt: tip the block backward so its front face comes up, moves: {up: north, north: down, down: south, south: up, east: east, west: west}}
    - {id: flip_right, prompt: tip the block to the right so its left face comes up, moves: {up: east, east: down, down: west, west: up, north: north, south: south}}
    - {id: flip_forward, prompt: tip the block forward so its back face comes up, moves: {up: south, south: down, down: north, north: up, east: east, west: west}}
    - {id: flip_left, prompt: tip the block to the left so its right face comes up, moves: {up: west, west: down, down: east, east: up, north: north, south: south}}
  # The 20 of the 24 orientations in which the stepped face_A is not down (not support-stable).
  # flip_backward / flip_right alone would split them into disconnected classes (a tip that
  # would put face_A down leaves X_c), so their inverses flip_forward / flip_left are declared too.
  configurations:
    - id: A-up.E-left
      assignment: {up: face_A, down: face_F, north: face_D, south: face_B, east: face_C, west: face_E}
    - id: B-up.E-left
      assignment: {up: face_B, down: face_D, north: face_A, south: face_F, east: face_C, west: face_E}
    - id: E-up.F-left
      assignment: {up: face_E, down: face_C, north: face_D, south: face_B, east: face_A, west: face_F}
    - id: E-up.D-left
      assignment: {up: face_E, down: face_C, north: face_A, south: face_F, east: face_B, west: face_D}
    - id: B-up.F-left
      assignment: {up: face_B, down: face_D, north: face_E, south: face_C, east: face_A, west: face_F}
    - id: D-up.E-left
      assignment: {up: face_D, down: face_B, north: face_F, south: face_A, east: face_C, west: face_E}
    - id: E-up.A-left
      assignment: {up: face_E, down: face_C, north: face_B, south: face_D, east: face_F, west: face_A}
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
