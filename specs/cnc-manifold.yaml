# CNC manifold: the "CNC" tier's prismatic part, a 40 mm machined manifold block whose three
# inspected faces each mix feature types (holes, counterbores, a groove, a step, form), with
# relations within and across faces, declared groups and functions. Presentation and region
# frames as the block family (specs/block-l1.yaml).
# face_A (mounting face): a four-hole bolt pattern (6 mm blind holes on a 24 mm square) around a
#   central counterbored supply port CB1 (10 mm seat, 6 mm bore); true position, bolt spacing,
#   coaxiality and flatness.
# face_B (sealing face): a straight seal groove G1 (24 x 4 x 2 mm) in its lower half and a
#   counterbored return port CB2 above it; the land carries flatness and a dent requirement.
# face_C (clamping face): a 5 mm step down beyond u = 28 mm (the lower tread is 12 mm wide) with
#   two counterbored clamp seats CB3, CB4 and a 6 mm pilot hole H5 on the higher tread; step
#   height, seat-depth consistency and positions. The block stands stably on face_C: its centre
#   of mass (u = 20) lies over the higher tread, so all 24 rotations stay support-stable.
# Relations across faces: the port bores CB1 (face_A) and CB2 (face_B) must match in diameter.
# face_D, face_E, face_F are not inspected and carry one, two and zero marker holes; every face
# has a distinct appearance signature. Each inspected face is its own primary datum plane with
# its v_min and u_min edges as secondary and tertiary datums (on face_C both lie on the higher
# tread's side, as on the stepped block).
# Presentation: the 24 rotations of a cube (face_A opposite face_F, face_B opposite face_D,
# face_C opposite face_E), flip_backward / flip_right skills, LOOK library top / left / front /
# right (single-slot views), as block-l1.
schema: frame-spec/1
id: cnc-manifold
title: CNC manifold with bolt pattern and ports, seal groove and stepped clamping face
family: cube
units: mm

concepts:
  - {id: hole_1, kind: feature, name: bolt hole 1, aliases: [hole 1, H1], requirements: [H1-DIA, H1-POS]}
  - {id: hole_2, kind: feature, name: bolt hole 2, aliases: [hole 2, H2], requirements: [H2-DIA, H2-POS]}
  - {id: hole_3, kind: feature, name: bolt hole 3, aliases: [hole 3, H3], requirements: [H3-DIA, H3-POS]}
  - {id: hole_4, kind: feature, name: bolt hole 4, aliases: [hole 4, H4], requirements: [H4-DIA, H4-POS]}
  - {id: supply_port, kind: feature, name: supply port, aliases: [supply bore, port counterbore, CB1], requirements: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS]}
  - {id: return_port, kind: feature, name: return port, aliases: [return bore, CB2], requirements: [CB2-OD, CB2-ID, CB2-SEAT, CB2-POS]}
  - {id: seal_groove, kind: feature, name: seal groove, aliases: [o-ring groove, G1], requirements: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]}
  - {id: step, kind: feature, name: step, aliases: [step height, shoulder, S1], requirements: [S1-HEIGHT]}
  - {id: seat_1, kind: feature, name: clamp seat 1, aliases: [counterbore 3, CB3], requirements: [CB3-OD, CB3-ID, CB3-SEAT, CB3-POS]}
  - {id: seat_2, kind: feature, name: clamp seat 2, aliases: [counterbore 4, CB4], requirements: [CB4-OD, CB4-ID, CB4-SEAT, CB4-POS]}
  - {id: pilot_hole, kind: feature, name: pilot hole, aliases: [H5], requirements: [H5-DIA, H5-POS]}
  - {id: bolt_spacing, kind: group, name: bolt spacing, aliases: [bolt hole spacing, hole spacing, pattern spacing], requirements: [S-H12, S-H23]}
  - {id: bolt_pattern, kind: group, name: bolt pattern, aliases: [hole pattern], includes: [hole_1, hole_2, hole_3, hole_4, bolt_spacing]}
  - {id: port_consistency, kind: group, name: port consistency, aliases: [port bore consistency, matching ports], requirements: [PORT-CONS]}
  - {id: seat_consistency, kind: group, name: seat consistency, aliases: [seat depth consistency, consistent seats], requirements: [CB-CONS]}
  - {id: mounting_face, kind: region, name: mounting face, aliases: [face A, mounting surface], requirements: [A-FLAT]}
  - {id: sealing_face, kind: region, name: sealing face, aliases: [face B, sealing surface, seal face], requirements: [B-FLAT, B-DENT]}
  - {id: mounting_interface, kind: group, name: mounting interface, aliases: [mounting flange, port interface], includes: [bolt_pattern, supply_port, mounting_face]}
  - {id: seal_interface, kind: group, name: seal interface, aliases: [sealing interface, seal land], includes: [seal_groove, return_port, sealing_face]}
  - {id: clamp_interface, kind: group, name: clamping interface, aliases: [clamp interface, clamping face, face C], includes: [seat_1, seat_2, seat_consistency, step, pilot_hole]}
  - {id: assembly_ready, kind: function, name: ready for assembly, aliases: [assembly readiness, ready to assemble, fit for assembly], includes: [mounting_interface, clamp_interface]}
  - {id: leak_tight, kind: function, name: leak tight, aliases: [leak free, leak proof, seal tightly], includes: [seal_interface, port_consistency]}
  - {id: full_conformance, kind: function, name: full conformance, aliases: [full inspection, all requirements], includes: [assembly_ready, leak_tight]}

regions:
  - {id: face_A, description: square mounting face with four holes in a square around a central counterbored port, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 4, counterbore: 1}, layout: square_pattern_port}}
  - {id: face_B, description: square sealing face with a straight groove across its lower half and a counterbored port above it, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {groove: 1, counterbore: 1}, layout: seal_groove_port}}
  - {id: face_C, description: square clamping face stepped down along one edge with two counterbored seats and a hole on the higher tread, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {step: 1, counterbore: 2, hole: 1}, layout: stepped}}
  - {id: face_D, description: square face with one small marker hole near a corner, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 1}, layout: corner_marker}}
  - {id: face_E, description: square face with two small marker holes side by side, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 2}, layout: marker_pair}}
  - {id: face_F, description: plain square face without features, size_u_mm: 40, size_v_mm: 40, height_mm: 40, signature: {features: {}, layout: plain}}

features:
  - {id: H1, type: hole, region: face_A, center_u_mm: 8, center_v_mm: 8, diameter_mm: 6, depth_mm: 6}
  - {id: H2, type: hole, region: face_A, center_u_mm: 32, center_v_mm: 8, diameter_mm: 6, depth_mm: 6}
  - {id: H3, type: hole, region: face_A, center_u_mm: 32, center_v_mm: 32, diameter_mm: 6, depth_mm: 6}
  - {id: H4, type: hole, region: face_A, center_u_mm: 8, center_v_mm: 32, diameter_mm: 6, depth_mm: 6}
  - {id: CB1, type: counterbore, region: face_A, center_u_mm: 20, center_v_mm: 20, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6, depth_mm: 9}
  - {id: G1, type: groove, region: face_B, center_u_mm: 20, center_v_mm: 10, length_mm: 24, width_mm: 4, depth_mm: 2, angle_deg: 0}
  - {id: CB2, type: counterbore, region: face_B, center_u_mm: 20, center_v_mm: 27, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6, depth_mm: 9}
  - {id: S1, type: step, region: face_C, axis: u, boundary_mm: 28, height_mm: 5}
  - {id: CB3, type: counterbore, region: face_C, center_u_mm: 10, center_v_mm: 12, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6, depth_mm: 9}
  - {id: CB4, type: counterbore, region: face_C, center_u_mm: 10, center_v_mm: 28, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: H5, type: hole, region: face_C, center_u_mm: 20, center_v_mm: 20, diameter_mm: 6, depth_mm: 6}
  - {id: M1, type: hole, region: face_D, center_u_mm: 8, center_v_mm: 32, diameter_mm: 3, depth_mm: 2}
  - {id: M2, type: hole, region: face_E, center_u_mm: 12, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}
  - {id: M3, type: hole, region: face_E, center_u_mm: 28, center_v_mm: 20, diameter_mm: 3, depth_mm: 2}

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
  - {id: S-H12, characteristic: spacing, relates: [H1-POS, H2-POS], nominal_mm: 24.0, tolerance_mm: 0.1}
  - {id: S-H23, characteristic: spacing, relates: [H2-POS, H3-POS], nominal_mm: 24.0, tolerance_mm: 0.1}
  - {id: CB1-OD, characteristic: outer_diameter, region: face_A, feature: CB1, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [A-P]}
  - {id: CB1-ID, characteristic: inner_diameter, region: face_A, feature: CB1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A-P]}
  - {id: CB1-SEAT, characteristic: seat_depth, region: face_A, feature: CB1, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [A-P]}
  - {id: CB1-COAX, characteristic: coaxiality, region: face_A, feature: CB1, upper_limit_mm: 0.1, datums: [A-P, A-B, A-C]}
  - {id: CB1-POS, characteristic: true_position, region: face_A, feature: CB1, upper_limit_mm: 0.15, datums: [A-P, A-B, A-C]}
  - {id: A-FLAT, characteristic: flatness, region: face_A, upper_limit_mm: 0.04, datums: [A-P]}
  - {id: G1-LEN, characteristic: groove_length, region: face_B, feature: G1, nominal_mm: 24.0, tolerance_mm: 0.08, datums: [B-P]}
  - {id: G1-WID, characteristic: groove_width, region: face_B, feature: G1, nominal_mm: 4.0, tolerance_mm: 0.08, datums: [B-P]}
  - {id: G1-DEPTH, characteristic: groove_depth, region: face_B, feature: G1, nominal_mm: 2.0, tolerance_mm: 0.05, datums: [B-P]}
  - {id: G1-PAR, characteristic: parallelism, region: face_B, feature: G1, upper_limit_mm: 0.05, datums: [B-P]}
  - {id: CB2-OD, characteristic: outer_diameter, region: face_B, feature: CB2, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [B-P]}
  - {id: CB2-ID, characteristic: inner_diameter, region: face_B, feature: CB2, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [B-P]}
  - {id: CB2-SEAT, characteristic: seat_depth, region: face_B, feature: CB2, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [B-P]}
  - {id: CB2-POS, characteristic: true_position, region: face_B, feature: CB2, upper_limit_mm: 0.15, datums: [B-P, B-B, B-C]}
  - {id: B-FLAT, characteristic: flatness, region: face_B, upper_limit_mm: 0.05, datums: [B-P]}
  - {id: B-DENT, characteristic: defect_depth, region: face_B, upper_limit_mm: 0.12, datums: [B-P]}
  - {id: PORT-CONS, characteristic: consistency, relates: [CB1-ID, CB2-ID], upper_limit_mm: 0.05}
  - {id: S1-HEIGHT, characteristic: step_height, region: face_C, feature: S1, nominal_mm: 5.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB3-OD, characteristic: outer_diameter, region: face_C, feature: CB3, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB3-ID, characteristic: inner_diameter, region: face_C, feature: CB3, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB3-SEAT, characteristic: seat_depth, region: face_C, feature: CB3, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB3-POS, characteristic: true_position, region: face_C, feature: CB3, upper_limit_mm: 0.15, datums: [C-P, C-B, C-C]}
  - {id: CB4-OD, characteristic: outer_diameter, region: face_C, feature: CB4, nominal_mm: 10.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB4-ID, characteristic: inner_diameter, region: face_C, feature: CB4, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB4-SEAT, characteristic: seat_depth, region: face_C, feature: CB4, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: CB4-POS, characteristic: true_position, region: face_C, feature: CB4, upper_limit_mm: 0.15, datums: [C-P, C-B, C-C]}
  - {id: CB-CONS, characteristic: consistency, relates: [CB3-SEAT, CB4-SEAT], upper_limit_mm: 0.05}
  - {id: H5-DIA, characteristic: diameter, region: face_C, feature: H5, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [C-P]}
  - {id: H5-POS, characteristic: true_position, region: face_C, feature: H5, upper_limit_mm: 0.1, datums: [C-P, C-B, C-C]}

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
