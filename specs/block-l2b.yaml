# Block L2B: the block family at level L2B, features moved and added and faces made alike, with the
# L1 inspection roles kept. What changed vs block-l1:
# - Morphology: the 40 mm cube has 1 mm chamfers on every edge, so each flat face (the region) is
#   38 x 38 mm and its datum edges are the chamfer boundaries; all 24 rotations stay legal.
# - Moved features: the bolt pattern on face_A is a 20 mm square; the seal groove on face_B moved
#   to the upper half of the face; the two counterbores on face_C sit on a diagonal.
# - Added non-inspected features: an 8 mm pilot hole at the centre of the bolt pattern, a second
#   shallow dent on the sealing face (the deepest dent sets the defect depth), and marker features
#   on all three other faces.
# - Appearance (harder for the VLM): face_E carries four small holes in a square (vs five holes on
#   face_A: one count apart), face_D a short marker slot (same type and count as the seal groove)
#   and face_F two plain holes on the same diagonal as the counterbores of face_C (alike when
#   counterbores are read as holes). No face is plain any more; every signature is still distinct.
#   The chamfers glint in side views, so the side LOOKs are less reliable (weight 0.7); a rear view
#   is added to the library.
# Inspection roles as in L1: face_A mounting face (bolt pattern, spacing, flatness), face_B sealing
# face (seal groove, flatness, dents), face_C clamping face (two counterbored screw seats,
# coaxiality, position, seat consistency). Region frames: (u, v) in mm from the flat face's datum
# corner, w outward; each inspected face is its own primary datum plane with its v_min and u_min
# edges as secondary and tertiary datums. Topology as in L1 (face_A opposite face_F, face_B
# opposite face_D, face_C opposite face_E).
schema: frame-spec/1
id: block-l2b
title: Block L2B, a chamfered 40 mm block with moved features, pilot hole and look-alike faces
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
  - {id: face_A, description: chamfered square mounting face with four bolt holes in a square around a larger central pilot hole, size_u_mm: 38, size_v_mm: 38, height_mm: 40, signature: {features: {hole: 5}, layout: square_pattern_pilot}}
  - {id: face_B, description: chamfered square sealing face with one straight groove across its upper half, size_u_mm: 38, size_v_mm: 38, height_mm: 40, signature: {features: {groove: 1}, layout: seal_groove}}
  - {id: face_C, description: chamfered square clamping face with two counterbored holes on a diagonal, size_u_mm: 38, size_v_mm: 38, height_mm: 40, signature: {features: {counterbore: 2}, layout: diagonal_pair}}
  - {id: face_D, description: chamfered square face with one short marker slot at its centre, size_u_mm: 38, size_v_mm: 38, height_mm: 40, signature: {features: {groove: 1}, layout: marker_slot}}
  - {id: face_E, description: chamfered square face with four small marker holes in a square, size_u_mm: 38, size_v_mm: 38, height_mm: 40, signature: {features: {hole: 4}, layout: square_pattern}}
  - {id: face_F, description: chamfered square face with two plain holes on a diagonal, size_u_mm: 38, size_v_mm: 38, height_mm: 40, signature: {features: {hole: 2}, layout: diagonal_pair}}

features:
  - {id: H1, type: hole, region: face_A, center_u_mm: 9, center_v_mm: 9, diameter_mm: 6, depth_mm: 6}
  - {id: H2, type: hole, region: face_A, center_u_mm: 29, center_v_mm: 9, diameter_mm: 6, depth_mm: 6}
  - {id: H3, type: hole, region: face_A, center_u_mm: 29, center_v_mm: 29, diameter_mm: 6, depth_mm: 6}
  - {id: H4, type: hole, region: face_A, center_u_mm: 9, center_v_mm: 29, diameter_mm: 6, depth_mm: 6}
  - {id: P1, type: hole, region: face_A, center_u_mm: 19, center_v_mm: 19, diameter_mm: 8, depth_mm: 4}
  - {id: G1, type: groove, region: face_B, center_u_mm: 19, center_v_mm: 28, length_mm: 24, width_mm: 4, depth_mm: 2, angle_deg: 0}
  - {id: CB1, type: counterbore, region: face_C, center_u_mm: 11, center_v_mm: 11, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6, depth_mm: 9}
  - {id: CB2, type: counterbore, region: face_C, center_u_mm: 27, center_v_mm: 27, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: M1, type: groove, region: face_D, center_u_mm: 19, center_v_mm: 19, length_mm: 12, width_mm: 3, depth_mm: 1, angle_deg: 90}
  - {id: M2, type: hole, region: face_E, center_u_mm: 9, center_v_mm: 9, diameter_mm: 3, depth_mm: 2}
  - {id: M3, type: hole, region: face_E, center_u_mm: 29, center_v_mm: 9, diameter_mm: 3, depth_mm: 2}
  - {id: M4, type: hole, region: face_E, center_u_mm: 29, center_v_mm: 29, diameter_mm: 3, depth_mm: 2}
  - {id: M5, type: hole, region: face_E, center_u_mm: 9, center_v_mm: 29, diameter_mm: 3, depth_mm: 2}
  - {id: M6, type: hole, region: face_F, center_u_mm: 11, center_v_mm: 11, diameter_mm: 5, depth_mm: 4}
  - {id: M7, type: hole, region: face_F, center_u_mm: 27, center_v_mm: 27, diameter_mm: 5, depth_mm: 4}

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
  - {id: S-H12, characteristic: spacing, relates: [H1-POS, H2-POS], nominal_mm: 20.0, tolerance_mm: 0.1}
  - {id: S-H23, characteristic: spacing, relates: [H2-POS, H3-POS], nominal_mm: 20.0, tolerance_mm: 0.1}
  - {id: A-FLAT, characteristic: flatness, region: face_A, upper_limit_mm: 0.04, datums: [A-P]}
  - {id: G1-LEN, characteristic: groove_length, region: face_B, feature: G1, nominal_mm: 24.0, tolerance_mm: 0.08, datums: [B-P]}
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
    - {id: look_left, target_slots: [west], weight: 0.7}
    - {id: look_front, target_slots: [south], weight: 0.7}
    - {id: look_right, target_slots: [east], weight: 0.7}
    - {id: look_back, target_slots: [north], weight: 0.7}
  skills:
    - {id: flip_backward, prompt: flip the block backward so its front face comes up, moves: {up: north, north: down, down: south, south: up, east: east, west: west}}
    - {id: flip_right, prompt: flip the block to the right so its left face comes up, moves: {up: east, east: down, down: west, west: up, north: north, south: south}}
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
    - id: F-up.B-left
      assignment: {up: face_F, down: face_A, north: face_C, south: face_E, east: face_D, west: face_B}
    - id: A-up.B-left
      assignment: {up: face_A, down: face_F, north: face_E, south: face_C, east: face_D, west: face_B}
    - id: A-up.D-left
      assignment: {up: face_A, down: face_F, north: face_C, south: face_E, east: face_B, west: face_D}
    - id: F-up.D-left
      assignment: {up: face_F, down: face_A, north: face_E, south: face_C, east: face_B, west: face_D}
    - id: C-up.B-left
      assignment: {up: face_C, down: face_E, north: face_A, south: face_F, east: face_D, west: face_B}
    - id: E-up.B-left
      assignment: {up: face_E, down: face_C, north: face_F, south: face_A, east: face_D, west: face_B}
    - id: E-up.D-left
      assignment: {up: face_E, down: face_C, north: face_A, south: face_F, east: face_B, west: face_D}
    - id: C-up.D-left
      assignment: {up: face_C, down: face_E, north: face_F, south: face_A, east: face_B, west: face_D}
    - id: D-up.F-left
      assignment: {up: face_D, down: face_B, north: face_C, south: face_E, east: face_A, west: face_F}
    - id: B-up.F-left
      assignment: {up: face_B, down: face_D, north: face_E, south: face_C, east: face_A, west: face_F}
    - id: B-up.A-left
      assignment: {up: face_B, down: face_D, north: face_C, south: face_E, east: face_F, west: face_A}
    - id: D-up.A-left
      assignment: {up: face_D, down: face_B, north: face_E, south: face_C, east: face_F, west: face_A}
    - id: E-up.F-left
      assignment: {up: face_E, down: face_C, north: face_D, south: face_B, east: face_A, west: face_F}
    - id: C-up.F-left
      assignment: {up: face_C, down: face_E, north: face_B, south: face_D, east: face_A, west: face_F}
    - id: C-up.A-left
      assignment: {up: face_C, down: face_E, north: face_D, south: face_B, east: face_F, west: face_A}
    - id: E-up.A-left
      assignment: {up: face_E, down: face_C, north: face_B, south: face_D, east: face_F, west: face_A}
