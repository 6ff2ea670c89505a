# Block L2A: the block family at level L2A, changed global morphology with the L1 inspection roles
# kept. What changed vs block-l1 (a 40 mm cube):
# - Proportions: a 50 x 40 x 30 mm rectangular block (body x = 50, y = 40, z = 30). The faces are
#   no longer alike in size: face_A / face_F are 50 x 40 (height 30 when up), face_B / face_D are
#   50 x 30 (height 40), face_C / face_E are 40 x 30 (height 50).
# - Presentation: the fixture nest holds the block with its longest horizontal edge east-west, so
#   only 12 of the 24 cube rotations are legal configurations (the 40 x 30 end faces come up only
#   with the 50 mm edge vertical). flip_right is legal only from some of them; a turn_around skill
#   (half turn about the vertical) is added so that every face stays within reach.
# - Layout: the bolt pattern on face_A is a 34 x 24 mm rectangle; the seal groove on face_B is
#   30 mm long; the counterbores on face_C sit across a 40 mm wide end face.
# - Appearance (harder for the VLM): the non-inspected faces now resemble the inspected ones:
#   face_F carries three marker holes (vs four bolt holes on face_A: one count apart), face_D a
#   short marker slot (same feature type and count as the seal groove of face_B, other layout) and
#   face_E two plain holes in the same pair layout as the two counterbores of face_C (a VLM that
#   reads counterbores as holes sees them alike). Every face signature is still distinct.
# Inspection roles as in L1: face_A mounting face (bolt pattern, spacing, flatness), face_B sealing
# face (seal groove, flatness, a dent), face_C clamping face (two counterbored screw seats,
# coaxiality, position, seat consistency). Region frames: (u, v) in mm from the face's datum
# corner (u along the longer edge), w outward; each inspected face is its own primary datum plane
# with its v_min and u_min edges as secondary and tertiary datums.
schema: frame-spec/1
id: block-l2a
title: Block L2A, a 50 x 40 x 30 mm rectangular block with bolt pattern, seal groove and screw seats
family: cube
units: mm

concepts:
  - {id: hole_1, kind: feature, name: bolt hole 1, aliases: [hole 1, H1], requirements: [H1-DIA, H1-POS]}
  - {id: hole_2, kind: feature, name: bolt hole 2, aliases: [hole 2, H2], requirements: [H2-DIA, H2-POS]}
  - {id: hole_3, kind: feature, name: bolt hole 3, aliases: [hole 3, H3], requirements: [H3-DIA, H3-POS]}
  - {id: hole_4, kind: feature, name: bolt hole 4, aliases: [hole 4, H4], requirements: [H4-DIA, H4-POS]}
  - {id: bolt_spacing, kind: group, name: bolt spacing, aliases: [bolt hole spacing, hole spacing, pattern spacing], requirements: [S-H12, S-H23]}
  - {id: bolt_pattern, kind: group, name: bolt pattern, aliases: [hole pattern, bolt circle], includes: [hole_1, hole_2, hole_3, hole_4, bolt_spacing]}
  - {id: mounting_face, kind: region, name: mounting face, aliases: [face A, mounting surface], requirements: [A-FLAT]}
  - {id: mounting_interface, kind: group, name: mounting interface, aliases: [mounting flange], includes: [bolt_pattern, mounting_face]}
  - {id: seal_groove, kind: feature, name: seal groove, aliases: [o-ring groove, G1], requirements: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]}
  - {id: sealing_face, kind: region, name: sealing face, aliases: [face B, sealing surface, seal face], requirements: [B-FLAT, B-DENT]}
  - {id: seal_interface, kind: group, name: seal interface, aliases: [sealing interface, seal land], includes: [seal_groove, sealing_face]}
  - {id: counterbore_1, kind: feature, name: counterbore 1, aliases: [CB1], requirements: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS]}
  - {id: counterbore_2, kind: feature, name: counterbore 2, aliases: [CB2], requirements: [CB2-OD, CB2-ID, CB2-SEAT, CB2-POS]}
  - {id: seat_consistency, kind: group, name: seat consistency, aliases: [counterbore seats, seat depth consistency], requirements: [CB-CONS]}
  - {id: clamp_seats, kind: group, name: clamp seats, aliases: [counterbore pair, clamping interface, face C], includes: [counterbore_1, counterbore_2, seat_consistency]}
  - {id: assembly_ready, kind: function, name: ready for assembly, aliases: [assembly readiness, ready to assemble, fit for assembly], includes: [mounting_interface, clamp_seats]}
  - {id: leak_tight, kind: function, name: leak tight, aliases: [leak free, leak proof, seal tightly], includes: [seal_interface, bolt_pattern]}
  - {id: full_conformance, kind: function, name: full conformance, aliases: [full inspection, all requirements], includes: [assembly_ready, leak_tight]}

regions:
  - {id: face_A, description: large 50 x 40 mounting face with four holes in a rectangular bolt pattern, size_u_mm: 50, size_v_mm: 40, height_mm: 30, signature: {features: {hole: 4}, layout: rectangular_pattern}}
  - {id: face_B, description: long 50 x 30 sealing face with one long groove along its lower half, size_u_mm: 50, size_v_mm: 30, height_mm: 40, signature: {features: {groove: 1}, layout: seal_groove}}
  - {id: face_C, description: 40 x 30 end face with two counterbored holes side by side, size_u_mm: 40, size_v_mm: 30, height_mm: 50, signature: {features: {counterbore: 2}, layout: pair}}
  - {id: face_D, description: long 50 x 30 face with one short marker slot at its centre, size_u_mm: 50, size_v_mm: 30, height_mm: 40, signature: {features: {groove: 1}, layout: marker_slot}}
  - {id: face_E, description: 40 x 30 end face with two plain holes side by side, size_u_mm: 40, size_v_mm: 30, height_mm: 50, signature: {features: {hole: 2}, layout: pair}}
  - {id: face_F, description: large 50 x 40 face with three small marker holes in a row, size_u_mm: 50, size_v_mm: 40, height_mm: 30, signature: {features: {hole: 3}, layout: marker_row}}

features:
  - {id: H1, type: hole, region: face_A, center_u_mm: 8, center_v_mm: 8, diameter_mm: 6, depth_mm: 6}
  - {id: H2, type: hole, region: face_A, center_u_mm: 42, center_v_mm: 8, diameter_mm: 6, depth_mm: 6}
  - {id: H3, type: hole, region: face_A, center_u_mm: 42, center_v_mm: 32, diameter_mm: 6, depth_mm: 6}
  - {id: H4, type: hole, region: face_A, center_u_mm: 8, center_v_mm: 32, diameter_mm: 6, depth_mm: 6}
  - {id: G1, type: groove, region: face_B, center_u_mm: 25, center_v_mm: 10, length_mm: 30, width_mm: 4, depth_mm: 2, angle_deg: 0}
  - {id: CB1, type: counterbore, region: face_C, center_u_mm: 12, center_v_mm: 15, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6, depth_mm: 9}
  - {id: CB2, type: counterbore, region: face_C, center_u_mm: 28, center_v_mm: 15, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: M1, type: groove, region: face_D, center_u_mm: 25, center_v_mm: 15, length_mm: 12, width_mm: 3, depth_mm: 1, angle_deg: 0}
  - {id: M2, type: hole, region: face_E, center_u_mm: 12, center_v_mm: 15, diameter_mm: 5, depth_mm: 4}
  - {id: M3, type: hole, region: face_E, center_u_mm: 28, center_v_mm: 15, diameter_mm: 5, depth_mm: 4}
  - {id: M4, type: hole, region: face_F, center_u_mm: 15, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}
  - {id: M5, type: hole, region: face_F, center_u_mm: 25, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}
  - {id: M6, type: hole, region: face_F, center_u_mm: 35, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}

datums:
  - {id: A-P, primitive: plane, region: face_A}
  - {id: A-B, primitive: edge, region: face_A, edge: v_min}
  - {id: A-C, primitive: edge, region: face_A, edge: u_min}
  - {id: B-P, primitive: plane, region: face_B}
  - {id: B-B, primitive: edge, region: face_B, edge: v_min}
  - {id: B-C, primitive: edge, region: face_B, edge: u_min}
  - {id: C-P, primitive: plane, region: face_C}
  - {id: C-B, primitive: edge, region: face_C, edge: v_min}
  - {id: C-C, primitive: edge, region: face_C, edge: u_min}

requirements:
  - {id: H1-DIA, characteristic: diameter, region: face_A, feature: H1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A-P]}
  - {id: H2-DIA, characteristic: diameter, region: face_A, feature: H2, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A-P]}
  - {id: H3-DIA, characteristic: diameter, region: face_A, feature: H3, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A-P]}
  - {id: H4-DIA, characteristic: diameter, region: face_A, feature: H4, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A-P]}
  - {id: H1-POS, characteristic: true_position, region: face_A, feature: H1, upper_limit_mm: 0.1, datums: [A-P, A-B, A-C]}
  - {id: H2-POS, characteristic: true_position, region: face_A, feature: H2, upper_limit_mm: 0.1, datums: [A-P, A-B, A-C]}
  - {id: H3-POS, characteristic: true_position, region: face_A, feature: H3, upper_limit_mm: 0.1, datums: [A-P, A-B, A-C]}
  - {id: H4-POS, characteristic: true_position, region: face_A, feature: H4, upper_limit_mm: 0.1, datums: [A-P, A-B, A-C]}
  - {id: S-H12, characteristic: spacing, relates: [H1-POS, H2-POS], nominal_mm: 34.0, tolerance_mm: 0.1}
  - {id: S-H23, characteristic: spacing, relates: [H2-POS, H3-POS], nominal_mm: 24.0, tolerance_mm: 0.1}
  - {id: A-FLAT, characteristic: flatness, region: face_A, upper_limit_mm: 0.04, datums: [A-P]}
  - {id: G1-LEN, characteristic: groove_length, region: face_B, feature: G1, nominal_mm: 30.0, tolerance_mm: 0.08, datums: [B-P]}
  - {id: G1-WID, characteristic: groove_width, region: face_B, feature: G1, nominal_mm: 4.0, tolerance_mm: 0.08, datums: [B-P]}
  - {id: G1-DEPTH, characteristic: groove_depth, region: face_B, feature: G1, nominal_mm: 2.0, tolerance_mm: 0.05, datums: [B-P]}
  - {id: G1-PAR, characteristic: parallelism, region: face_B, feature: G1, upper_limit_mm: 0.05, datums: [B-P]}
  - {id: B-FLAT, characteristic: flatness, region: face_B, upper_limit_mm: 0.05, datums: [B-P]}
  - {id: B-DENT, characteristic: defect_depth, region: face_B, upper_limit_mm: 0.12, datums: [B-P]}
  - {id: CB1-OD, characteristic: outer_diameter, region: face_C, feature: CB1, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB1-ID, characteristic: inner_diameter, region: face_C, feature: CB1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB1-SEAT, characteristic: seat_depth, region: face_C, feature: CB1, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB1-COAX, characteristic: coaxiality, region: face_C, feature: CB1, upper_limit_mm: 0.1, datums: [C-P, C-B, C-C]}
  - {id: CB1-POS, characteristic: true_position, region: face_C, feature: CB1, upper_limit_mm: 0.15, datums: [C-P, C-B, C-C]}
  - {id: CB2-OD, characteristic: outer_diameter, region: face_C, feature: CB2, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB2-ID, characteristic: inner_diameter, region: face_C, feature: CB2, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB2-SEAT, characteristic: seat_depth, region: face_C, feature: CB2, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB2-POS, characteristic: true_position, region: face_C, feature: CB2, upper_limit_mm: 0.15, datums: [C-P, C-B, C-C]}
  - {id: CB-CONS, characteristic: consistency, relates: [CB1-SEAT, CB2-SEAT], upper_limit_mm: 0.05}

verdict_rule: {type: all_conform}

presentation:
  slots: [up, down, north, south, east, west]
  scan_slots: [up]
  looks:
    - {id: look_top, target_slots: [up], weight: 1.0}
    - {id: look_left, target_slots: [west], weight: 0.8}
    - {id: look_front, target_slots: [south], weight: 0.7}
    - {id: look_right, target_slots: [east], weight: 0.8}
  skills:
    - {id: flip_backward, prompt: flip the block backward about its long east-west edge so its front face comes up, moves: {up: north, north: down, down: south, south: up, east: east, west: west}}
    - {id: flip_right, prompt: flip the block to the right so its left face comes up, moves: {up: east, east: down, down: west, west: up, north: north, south: south}}
    - {id: turn_around, prompt: turn the block end for end about the vertical, moves: {up: up, down: down, north: south, south: north, east: west, west: east}}
  # the 12 configurations with the block's longest horizontal edge east-west (of the 24 rotations)
  configurations:
    - id: A-up.E-left
      assignment: {up: face_A, down: face_F, north: face_D, south: face_B, east: face_C, west: face_E}
    - id: F-up.E-left
      assignment: {up: face_F, down: face_A, north: face_B, south: face_D, east: face_C, west: face_E}
    - id: F-up.C-left
      assignment: {up: face_F, down: face_A, north: face_D, south: face_B, east: face_E, west: face_C}
    - id: A-up.C-left
      assignment: {up: face_A, down: face_F, north: face_B, south: face_D, east: face_E, west: face_C}
    - id: B-up.E-left
      assignment: {up: face_B, down: face_D, north: face_A, south: face_F, east: face_C, west: face_E}
    - id: D-up.E-left
      assignment: {up: face_D, down: face_B, north: face_F, south: face_A, east: face_C, west: face_E}
    - id: D-up.C-left
      assignment: {up: face_D, down: face_B, north: face_A, south: face_F, east: face_E, west: face_C}
    - id: B-up.C-left
      assignment: {up: face_B, down: face_D, north: face_F, south: face_A, east: face_E, west: face_C}
    - id: C-up.B-left
      assignment: {up: face_C, down: face_E, north: face_A, south: face_F, east: face_D, west: face_B}
    - id: E-up.B-left
      assignment: {up: face_E, down: face_C, north: face_F, south: face_A, east: face_D, west: face_B}
    - id: E-up.D-left
      assignment: {up: face_E, down: face_C, north: face_A, south: face_F, east: face_B, west: face_D}
    - id: C-up.D-left
      assignment: {up: face_C, down: face_E, north: face_F, south: face_A, east: face_B, west: face_D}
