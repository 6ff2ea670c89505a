# Validation cube: a 40 mm cube whose faces carry every feature type the measurement expert
# measures, for the metrology validation benchmark and the episode tests of the operator library.
# face_A: two counterbores (blind and through inner bore); face_B: two grooves (one at 30°);
# face_C: a step (lower tread beyond u = 26 mm) with a hole on the upper tread; face_D: two deep
# blind holes (occlusion); face_E: a plain sealing face (flatness, surface dents); face_F: a deep
# narrow slot across the sweep (its floor is mostly shadowed from either single direction).
schema: frame-spec/1
id: validation-cube
title: Validation cube with counterbores, grooves, a step, deep holes and a sealing face
family: cube
units: mm
concepts:
- id: counterbores
  kind: group
  name: counterbores
  aliases: [counterbore pair, seats]
  requirements: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-COAX, CB-CONS]
- id: grooves
  kind: group
  name: grooves
  aliases: [slots, groove pair]
  requirements: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH]
- id: step
  kind: feature
  name: step
  aliases: [tread, step height, shoulder]
  requirements: [S1-HEIGHT, H6-DIA]
- id: deep_holes
  kind: group
  name: deep holes
  aliases: [deep bores, oil holes]
  requirements: [D1-DIA, D1-DEPTH, D2-DIA, D2-DEPTH, D-SPACING]
- id: sealing_face
  kind: region
  name: sealing face
  aliases: [sealing surface, seal face]
  requirements: [E-FLAT, E-DENT]
- id: deep_slot
  kind: feature
  name: deep slot
  aliases: [narrow slot, keyway]
  requirements: [G3-WID, G3-DEPTH, G3-PAR]
- id: full_conformance
  kind: function
  name: full conformance
  aliases: [full inspection, all requirements]
  includes: [counterbores, grooves, step, deep_holes, sealing_face, deep_slot]
regions:
- id: face_A
  description: square face with two counterbored holes
  size_u_mm: 40
  size_v_mm: 40
  height_mm: 40
  signature:
    features: {counterbore: 2}
    layout: pair
- id: face_B
  description: square face with two grooves, one of them inclined
  size_u_mm: 40
  size_v_mm: 40
  height_mm: 40
  signature:
    features: {groove: 2}
    layout: pair
- id: face_C
  description: square face with a step down and a hole on the upper tread
  size_u_mm: 40
  size_v_mm: 40
  height_mm: 40
  signature:
    features: {step: 1, hole: 1}
    layout: step
- id: face_D
  description: square face with two small deep holes
  size_u_mm: 40
  size_v_mm: 40
  height_mm: 40
  signature:
    features: {hole: 2}
    layout: pair
- id: face_E
  description: plain square sealing face
  size_u_mm: 40
  size_v_mm: 40
  height_mm: 40
  signature:
    features: {}
    layout: sealing
- id: face_F
  description: square face with one deep narrow slot
  size_u_mm: 40
  size_v_mm: 40
  height_mm: 40
  signature:
    features: {groove: 1}
    layout: single_slot
features:
- {id: CB1, type: counterbore, region: face_A, center_u_mm: 12, center_v_mm: 20, outer_diameter_mm: 10, seat_depth_mm: 3,
  diameter_mm: 6, depth_mm: 9}
- {id: CB2, type: counterbore, region: face_A, center_u_mm: 28, center_v_mm: 20, outer_diameter_mm: 10, seat_depth_mm: 3,
  diameter_mm: 6}
- {id: G1, type: groove, region: face_B, center_u_mm: 20, center_v_mm: 10, length_mm: 24, width_mm: 4, depth_mm: 2, angle_deg: 0}
- {id: G2, type: groove, region: face_B, center_u_mm: 20, center_v_mm: 27, length_mm: 16, width_mm: 3, depth_mm: 1.5, angle_deg: 30}
- {id: S1, type: step, region: face_C, axis: u, boundary_mm: 26, height_mm: 5}
- {id: H6, type: hole, region: face_C, center_u_mm: 12, center_v_mm: 20, diameter_mm: 6, depth_mm: 4}
- {id: D1, type: hole, region: face_D, center_u_mm: 13, center_v_mm: 20, diameter_mm: 5, depth_mm: 8}
- {id: D2, type: hole, region: face_D, center_u_mm: 27, center_v_mm: 20, diameter_mm: 5, depth_mm: 8}
- {id: G3, type: groove, region: face_F, center_u_mm: 20, center_v_mm: 20, length_mm: 24, width_mm: 2.5, depth_mm: 5,
  angle_deg: 0}
datums:
- {id: F-P, primitive: plane, region: face_F}
- {id: A-P, primitive: plane, region: face_A}
- {id: A-B, primitive: edge, region: face_A, edge: v_min}
- {id: A-C, primitive: edge, region: face_A, edge: u_min}
- {id: B-P, primitive: plane, region: face_B}
- {id: B-B, primitive: edge, region: face_B, edge: v_min}
- {id: B-C, primitive: edge, region: face_B, edge: u_min}
- {id: C-P, primitive: plane, region: face_C}
- {id: C-B, primitive: edge, region: face_C, edge: v_min}
- {id: C-C, primitive: edge, region: face_C, edge: u_min}
- {id: D-P, primitive: plane, region: face_D}
- {id: D-B, primitive: edge, region: face_D, edge: v_min}
- {id: D-C, primitive: edge, region: face_D, edge: u_min}
- {id: E-P, primitive: plane, region: face_E}
requirements:
- id: CB1-OD
  characteristic: outer_diameter
  region: face_A
  feature: CB1
  nominal_mm: 10
  tolerance_mm: 0.05
  datums: &id001 [A-P]
- id: CB1-ID
  characteristic: inner_diameter
  region: face_A
  feature: CB1
  nominal_mm: 6
  tolerance_mm: 0.05
  datums: *id001
- id: CB1-SEAT
  characteristic: seat_depth
  region: face_A
  feature: CB1
  nominal_mm: 3
  tolerance_mm: 0.05
  datums: *id001
- id: CB1-DEPTH
  characteristic: inner_depth
  region: face_A
  feature: CB1
  nominal_mm: 9
  tolerance_mm: 0.1
  datums: *id001
- id: CB1-COAX
  characteristic: coaxiality
  region: face_A
  upper_limit_mm: 0.05
  datums: &id002 [A-P, A-B, A-C]
  feature: CB1
- id: CB1-POS
  characteristic: true_position
  region: face_A
  upper_limit_mm: 0.1
  datums: *id002
  feature: CB1
- id: CB2-OD
  characteristic: outer_diameter
  region: face_A
  feature: CB2
  nominal_mm: 10
  tolerance_mm: 0.05
  datums: *id001
- id: CB2-ID
  characteristic: inner_diameter
  region: face_A
  feature: CB2
  nominal_mm: 6
  tolerance_mm: 0.05
  datums: *id001
- id: CB2-SEAT
  characteristic: seat_depth
  region: face_A
  feature: CB2
  nominal_mm: 3
  tolerance_mm: 0.05
  datums: *id001
- id: CB2-COAX
  characteristic: coaxiality
  region: face_A
  upper_limit_mm: 0.05
  datums: *id002
  feature: CB2
- id: CB-CONS
  characteristic: consistency
  relates: [CB1-SEAT, CB2-SEAT]
  upper_limit_mm: 0.03
- id: G1-LEN
  characteristic: groove_length
  region: face_B
  feature: G1
  nominal_mm: 24
  tolerance_mm: 0.1
  datums: [B-P]
- id: G1-WID
  characteristic: groove_width
  region: face_B
  feature: G1
  nominal_mm: 4
  tolerance_mm: 0.05
  datums: [B-P]
- id: G1-DEPTH
  characteristic: groove_depth
  region: face_B
  feature: G1
  nominal_mm: 2
  tolerance_mm: 0.05
  datums: [B-P]
- id: G1-PAR
  characteristic: parallelism
  region: face_B
  upper_limit_mm: 0.03
  datums: [B-P]
  feature: G1
- id: G2-LEN
  characteristic: groove_length
  region: face_B
  feature: G2
  nominal_mm: 16
  tolerance_mm: 0.1
  datums: [B-P]
- id: G2-WID
  characteristic: groove_width
  region: face_B
  feature: G2
  nominal_mm: 3
  tolerance_mm: 0.05
  datums: [B-P]
- id: G2-DEPTH
  characteristic: groove_depth
  region: face_B
  feature: G2
  nominal_mm: 1.5
  tolerance_mm: 0.05
  datums: [B-P]
- id: S1-HEIGHT
  characteristic: step_height
  region: face_C
  feature: S1
  nominal_mm: 5
  tolerance_mm: 0.05
  datums: [C-P]
- id: H6-DIA
  characteristic: diameter
  region: face_C
  feature: H6
  nominal_mm: 6
  tolerance_mm: 0.05
  datums: [C-P]
- id: D1-DIA
  characteristic: diameter
  region: face_D
  feature: D1
  nominal_mm: 5
  tolerance_mm: 0.05
  datums: [D-P]
- id: D1-DEPTH
  characteristic: depth
  region: face_D
  feature: D1
  nominal_mm: 8
  tolerance_mm: 0.05
  datums: [D-P]
- id: D2-DIA
  characteristic: diameter
  region: face_D
  feature: D2
  nominal_mm: 5
  tolerance_mm: 0.05
  datums: [D-P]
- id: D2-DEPTH
  characteristic: depth
  region: face_D
  feature: D2
  nominal_mm: 8
  tolerance_mm: 0.05
  datums: [D-P]
- id: D1-POS
  characteristic: true_position
  region: face_D
  upper_limit_mm: 0.1
  datums: [D-P, D-B, D-C]
  feature: D1
- id: D2-POS
  characteristic: true_position
  region: face_D
  upper_limit_mm: 0.1
  datums: [D-P, D-B, D-C]
  feature: D2
- id: D-SPACING
  characteristic: spacing
  relates: [D1-POS, D2-POS]
  nominal_mm: 14
  tolerance_mm: 0.05
- id: E-FLAT
  characteristic: flatness
  region: face_E
  upper_limit_mm: 0.02
  datums: [E-P]
- id: E-DENT
  characteristic: defect_depth
  region: face_E
  upper_limit_mm: 0.02
  datums: [E-P]
- {id: G3-WID, characteristic: groove_width, region: face_F, feature: G3, nominal_mm: 2.5, tolerance_mm: 0.05,
  datums: [F-P]}
- {id: G3-DEPTH, characteristic: groove_depth, region: face_F, feature: G3, nominal_mm: 5, tolerance_mm: 0.05,
  datums: [F-P]}
- {id: G3-PAR, characteristic: parallelism, region: face_F, feature: G3, upper_limit_mm: 0.03, datums: [F-P]}
verdict_rule: {type: all_conform}
presentation:
  slots: [up, down, north, south, east, west]
  scan_slots: [up]
  looks:
  - id: look_top
    target_slots: [up]
    weight: 1.0
  - id: look_left
    target_slots: [west]
    weight: 0.8
  - id: look_front
    target_slots: [south]
    weight: 0.8
  skills:
  - id: flip_backward
    prompt: flip the cube backward so its front face comes up
    moves: {up: north, north: down, down: south, south: up, east: east, west: west}
  - id: flip_right
    prompt: flip the cube to the right so its left face comes up
    moves: {up: east, east: down, down: west, west: up, north: north, south: south}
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
