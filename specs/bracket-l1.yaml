# Bracket L1: an L-bracket of two perpendicular flanges, 50 mm long. The base (mounting) flange is
# 40 mm deep and 10 mm thick; the upright flange stands 40 mm tall and is 8 mm thick. Four
# through mounting holes in a rectangular bolt pattern pierce the base flange (so they show on
# its underside too); the upright's inner face carries two counterbored screw seats whose inner
# bores go through (showing as two holes on the upright's back) and a shallow locating groove.
# Inspected faces: base_top (the mounting face, 50 x 32 mm, 10 mm above the table when the
# bracket rests on its base) and upright_front (the datum/clamping face, 50 x 30 mm, 8 mm above
# the table when the bracket lies on the back of its upright). Only `up` is scanned, so the two
# inspected faces are reached through the two stable rests base-down and upright-down, joined by
# tipping the bracket over its heel (flip_over / flip_back, slot permutations).
# Region frames: (u, v) in mm from the face's datum corner (u along the bracket's length), w
# outward. Datums: each inspected face is its own primary plane with its v_min and u_min edges as
# secondary and tertiary datums. L1: the two inspected faces look clearly different.
schema: frame-spec/1
id: bracket-l1
title: L-bracket L1 with bolt pattern, counterbored seats and a shallow groove
family: bracket
units: mm

concepts:
  - {id: hole_1, kind: feature, name: mounting hole 1, aliases: [hole 1, H1], requirements: [H1-DIA, H1-POS]}
  - {id: hole_2, kind: feature, name: mounting hole 2, aliases: [hole 2, H2], requirements: [H2-DIA, H2-POS]}
  - {id: hole_3, kind: feature, name: mounting hole 3, aliases: [hole 3, H3], requirements: [H3-DIA, H3-POS]}
  - {id: hole_4, kind: feature, name: mounting hole 4, aliases: [hole 4, H4], requirements: [H4-DIA, H4-POS]}
  - {id: counterbore_1, kind: feature, name: counterbore 1, aliases: [CB1, screw seat 1], requirements: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS]}
  - {id: counterbore_2, kind: feature, name: counterbore 2, aliases: [CB2, screw seat 2], requirements: [CB2-OD, CB2-ID, CB2-SEAT, CB2-POS]}
  - {id: groove, kind: feature, name: shallow groove, aliases: [locating groove, G1], requirements: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]}
  - {id: hole_spacing, kind: group, name: hole spacing, aliases: [bolt spacing, pattern spacing], requirements: [H-SPACING]}
  - {id: seat_consistency, kind: group, name: counterbore seat consistency, aliases: [seat consistency, seat depth consistency], requirements: [CB-CONS]}
  - {id: bolt_pattern, kind: group, name: bolt pattern, aliases: [hole pattern, bolt holes], includes: [hole_1, hole_2, hole_3, hole_4, hole_spacing]}
  - {id: mounting_face, kind: region, name: mounting face, aliases: [mounting surface, base face], requirements: [M-FLAT]}
  - {id: datum_face, kind: region, name: datum face, aliases: [upright face, clamping face, datum surface], requirements: [U-FLAT, U-DENT]}
  - {id: mounting_flange, kind: group, name: mounting flange, aliases: [base flange], includes: [bolt_pattern, mounting_face]}
  - {id: slot_interface, kind: group, name: slot interface, aliases: [clamp interface, upright interface], includes: [counterbore_1, counterbore_2, seat_consistency, groove]}
  - {id: assembly_ready, kind: function, name: ready for assembly, aliases: [assembly readiness, ready to assemble, fit for assembly], includes: [mounting_flange, slot_interface]}
  - {id: bolt_down, kind: function, name: ready to bolt down, aliases: [bolt-down readiness, fit for bolting], includes: [bolt_pattern, counterbore_1, counterbore_2, seat_consistency]}

regions:
  - {id: base_top, description: inner face of the base flange with four mounting holes in a rectangular pattern, size_u_mm: 50, size_v_mm: 32, height_mm: 10, signature: {features: {hole: 4}, layout: rectangular_pattern}}
  - {id: upright_front, description: inner face of the upright flange with two counterbored seats and a shallow groove below them, size_u_mm: 50, size_v_mm: 30, height_mm: 8, signature: {features: {counterbore: 2, groove: 1}, layout: seats_over_groove}}
  - {id: base_bottom, description: underside of the base flange where the four mounting holes exit, size_u_mm: 50, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 4}, layout: underside_pattern}}
  - {id: upright_back, description: back of the upright flange where the two counterbore bores exit, size_u_mm: 50, size_v_mm: 40, height_mm: 40, signature: {features: {hole: 2}, layout: bore_exits}}

features:
  - {id: H1, type: hole, region: base_top, center_u_mm: 8, center_v_mm: 8, diameter_mm: 6.6}
  - {id: H2, type: hole, region: base_top, center_u_mm: 42, center_v_mm: 8, diameter_mm: 6.6}
  - {id: H3, type: hole, region: base_top, center_u_mm: 42, center_v_mm: 24, diameter_mm: 6.6}
  - {id: H4, type: hole, region: base_top, center_u_mm: 8, center_v_mm: 24, diameter_mm: 6.6}
  - {id: CB1, type: counterbore, region: upright_front, center_u_mm: 10, center_v_mm: 20, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: CB2, type: counterbore, region: upright_front, center_u_mm: 40, center_v_mm: 20, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: G1, type: groove, region: upright_front, center_u_mm: 25, center_v_mm: 8, length_mm: 20, width_mm: 4, depth_mm: 1.5, angle_deg: 0}

datums:
  - {id: A, primitive: plane, region: base_top}
  - {id: B, primitive: edge, region: base_top, edge: v_min}
  - {id: C, primitive: edge, region: base_top, edge: u_min}
  - {id: D, primitive: plane, region: upright_front}
  - {id: E, primitive: edge, region: upright_front, edge: v_min}
  - {id: F, primitive: edge, region: upright_front, edge: u_min}

requirements:
  - {id: H1-DIA, characteristic: diameter, region: base_top, feature: H1, nominal_mm: 6.6, tolerance_mm: 0.05, datums: [A]}
  - {id: H2-DIA, characteristic: diameter, region: base_top, feature: H2, nominal_mm: 6.6, tolerance_mm: 0.05, datums: [A]}
  - {id: H3-DIA, characteristic: diameter, region: base_top, feature: H3, nominal_mm: 6.6, tolerance_mm: 0.05, datums: [A]}
  - {id: H4-DIA, characteristic: diameter, region: base_top, feature: H4, nominal_mm: 6.6, tolerance_mm: 0.05, datums: [A]}
  - {id: H1-POS, characteristic: true_position, region: base_top, feature: H1, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: H2-POS, characteristic: true_position, region: base_top, feature: H2, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: H3-POS, characteristic: true_position, region: base_top, feature: H3, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: H4-POS, characteristic: true_position, region: base_top, feature: H4, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: H-SPACING, characteristic: spacing, relates: [H1-POS, H2-POS], nominal_mm: 34, tolerance_mm: 0.1}
  - {id: M-FLAT, characteristic: flatness, region: base_top, upper_limit_mm: 0.04, datums: [A]}
  - {id: CB1-OD, characteristic: outer_diameter, region: upright_front, feature: CB1, nominal_mm: 10, tolerance_mm: 0.05, datums: [D]}
  - {id: CB1-ID, characteristic: inner_diameter, region: upright_front, feature: CB1, nominal_mm: 6, tolerance_mm: 0.05, datums: [D]}
  - {id: CB1-SEAT, characteristic: seat_depth, region: upright_front, feature: CB1, nominal_mm: 3, tolerance_mm: 0.05, datums: [D]}
  - {id: CB1-COAX, characteristic: coaxiality, region: upright_front, feature: CB1, upper_limit_mm: 0.1, datums: [D, E, F]}
  - {id: CB1-POS, characteristic: true_position, region: upright_front, feature: CB1, upper_limit_mm: 0.12, datums: [D, E, F]}
  - {id: CB2-OD, characteristic: outer_diameter, region: upright_front, feature: CB2, nominal_mm: 10, tolerance_mm: 0.05, datums: [D]}
  - {id: CB2-ID, characteristic: inner_diameter, region: upright_front, feature: CB2, nominal_mm: 6, tolerance_mm: 0.05, datums: [D]}
  - {id: CB2-SEAT, characteristic: seat_depth, region: upright_front, feature: CB2, nominal_mm: 3, tolerance_mm: 0.05, datums: [D]}
  - {id: CB2-POS, characteristic: true_position, region: upright_front, feature: CB2, upper_limit_mm: 0.12, datums: [D, E, F]}
  - {id: CB-CONS, characteristic: consistency, relates: [CB1-SEAT, CB2-SEAT], upper_limit_mm: 0.05}
  - {id: G1-LEN, characteristic: groove_length, region: upright_front, feature: G1, nominal_mm: 20, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-WID, characteristic: groove_width, region: upright_front, feature: G1, nominal_mm: 4, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-DEPTH, characteristic: groove_depth, region: upright_front, feature: G1, nominal_mm: 1.5, tolerance_mm: 0.05, datums: [D]}
  - {id: G1-PAR, characteristic: parallelism, region: upright_front, feature: G1, upper_limit_mm: 0.05, datums: [D]}
  - {id: U-FLAT, characteristic: flatness, region: upright_front, upper_limit_mm: 0.05, datums: [D]}
  - {id: U-DENT, characteristic: defect_depth, region: upright_front, upper_limit_mm: 0.15, datums: [D]}

verdict_rule: {type: all_conform}

presentation:
  # base-down: resting on the base underside, the base's inner face up and the upright's inner
  # face towards the front. flip_over tips the bracket backwards over its heel onto the back of
  # the upright (up -> back -> down -> front -> up); flip_back is the inverse tip.
  slots: [up, down, front, back]
  scan_slots: [up]
  looks:
    - {id: look_top, target_slots: [up], weight: 1.0}
    - {id: look_front, target_slots: [front], weight: 0.8}
    - {id: look_back, target_slots: [back], weight: 0.8}
    - {id: look_oblique, target_slots: [up, front], weight: 0.7}
  skills:
    - {id: flip_over, prompt: tip the bracket backwards over its heel so it lies on the back of its upright flange, moves: {up: back, back: down, down: front, front: up}}
    - {id: flip_back, prompt: tip the bracket forwards over its heel so it stands on the underside of its base flange, moves: {back: up, down: back, front: down, up: front}}
  configurations:
    - id: base-down
      assignment: {up: base_top, down: base_bottom, front: upright_front, back: upright_back}
    - id: upright-down
      assignment: {up: upright_front, down: upright_back, front: base_bottom, back: base_top}
