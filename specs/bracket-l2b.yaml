# Bracket L2B: a gusseted L-bracket with a deeper base and a thicker, shorter upright. Changed vs
# L1 (global morphology; the L1 inspection roles are kept: the same bolt pattern, counterbored
# seats, shallow groove, datum faces and requirements, resized to the new faces):
#   - two triangular end gussets (4 mm thick) tie the flanges together: they add two end faces
#     (gusset_left, gusset_right, not inspected) in two additional slots and two more LOOKs;
#     the inspected faces are the 40 mm between the gussets;
#   - the base flange is 50 mm deep and 8 mm thick (mounting face 40 x 40 mm, 8 mm above the
#     table), its four mounting holes are blind (6 mm deep) on a 24 x 24 mm pattern;
#   - the upright is 38 mm tall and 10 mm thick (datum face 40 x 30 mm, 10 mm above the table
#     when the bracket lies on its back): the two rests now scan at swapped heights;
#   - the base underside carries two blind counterbored locating-pin seats and a pair of key
#     grooves (not inspected).
# Harder for the VLM: the gussets shade the inner faces from the straight-down view (look_top is
# less reliable than in L1: weight 0.6), the two end views see the same gusset in both rests and
# separate nothing, and through the front and back views the faces come in look-alike pairs: the
# datum face ({counterbore 2, groove 1}) vs the base underside ({counterbore 2, groove 2}), one
# groove apart.
# Only `up` is scanned; base-down scans the mounting face, upright-down the datum face; the two
# rests are joined by tipping the bracket over its heel (flip_over / flip_back).
# Region frames: (u, v) in mm from the face's datum corner (u along the bracket's length), w
# outward. Datums: each inspected face is its own primary plane with its v_min and u_min edges.
schema: frame-spec/1
id: bracket-l2b
title: Gusseted L-bracket L2B with a deep base and a thick upright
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
  - {id: base_top, description: inner face of the base flange between the gussets with four blind mounting holes in a square pattern, size_u_mm: 40, size_v_mm: 40, height_mm: 8, signature: {features: {hole: 4}, layout: square_pattern}}
  - {id: upright_front, description: inner face of the upright flange between the gussets with two counterbored seats over a shallow groove, size_u_mm: 40, size_v_mm: 30, height_mm: 10, signature: {features: {counterbore: 2, groove: 1}, layout: seats_over_groove}}
  - {id: base_bottom, description: underside of the base flange with two blind counterbored pin seats between a pair of key grooves, size_u_mm: 48, size_v_mm: 50, height_mm: 38, signature: {features: {counterbore: 2, groove: 2}, layout: seats_between_keyways}}
  - {id: upright_back, description: back of the upright flange where the two counterbore bores exit, size_u_mm: 48, size_v_mm: 38, height_mm: 50, signature: {features: {hole: 2}, layout: bore_exits}}
  - {id: gusset_left, description: left end of the bracket showing the L profile filled by a triangular gusset, size_u_mm: 50, size_v_mm: 38, height_mm: 48, signature: {features: {}, layout: gusset_profile}}
  - {id: gusset_right, description: right end of the bracket showing the L profile filled by a triangular gusset, size_u_mm: 50, size_v_mm: 38, height_mm: 48, signature: {features: {}, layout: gusset_profile}}

features:
  - {id: H1, type: hole, region: base_top, center_u_mm: 8, center_v_mm: 8, diameter_mm: 6.6, depth_mm: 6}
  - {id: H2, type: hole, region: base_top, center_u_mm: 32, center_v_mm: 8, diameter_mm: 6.6, depth_mm: 6}
  - {id: H3, type: hole, region: base_top, center_u_mm: 32, center_v_mm: 32, diameter_mm: 6.6, depth_mm: 6}
  - {id: H4, type: hole, region: base_top, center_u_mm: 8, center_v_mm: 32, diameter_mm: 6.6, depth_mm: 6}
  - {id: CB1, type: counterbore, region: upright_front, center_u_mm: 10, center_v_mm: 18, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: CB2, type: counterbore, region: upright_front, center_u_mm: 30, center_v_mm: 18, outer_diameter_mm: 10, seat_depth_mm: 3, diameter_mm: 6}
  - {id: G1, type: groove, region: upright_front, center_u_mm: 20, center_v_mm: 7, length_mm: 16, width_mm: 4, depth_mm: 1.5, angle_deg: 0}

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
  - {id: H-SPACING, characteristic: spacing, relates: [H1-POS, H2-POS], nominal_mm: 24, tolerance_mm: 0.1}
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
  - {id: G1-LEN, characteristic: groove_length, region: upright_front, feature: G1, nominal_mm: 16, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-WID, characteristic: groove_width, region: upright_front, feature: G1, nominal_mm: 4, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-DEPTH, characteristic: groove_depth, region: upright_front, feature: G1, nominal_mm: 1.5, tolerance_mm: 0.05, datums: [D]}
  - {id: G1-PAR, characteristic: parallelism, region: upright_front, feature: G1, upper_limit_mm: 0.05, datums: [D]}
  - {id: U-FLAT, characteristic: flatness, region: upright_front, upper_limit_mm: 0.05, datums: [D]}
  - {id: U-DENT, characteristic: defect_depth, region: upright_front, upper_limit_mm: 0.15, datums: [D]}

verdict_rule: {type: all_conform}

presentation:
  # base-down: resting on the base underside, the base's inner face up and the upright's inner
  # face towards the front; the gusseted ends face left and right. flip_over tips the bracket
  # backwards over its heel onto the back of the upright (up -> back -> down -> front -> up;
  # the ends stay where they are); flip_back is the inverse tip.
  slots: [up, down, front, back, left, right]
  scan_slots: [up]
  looks:
    # look_oblique sees the datum face in both rests (up in one, front in the other), so the
    # gate's max-over-visible-regions score ties there; it is kept lighter than look_top.
    - {id: look_left, target_slots: [left], weight: 0.8}
    - {id: look_front, target_slots: [front], weight: 0.8}
    - {id: look_back, target_slots: [back], weight: 0.8}
    - {id: look_right, target_slots: [right], weight: 0.8}
    - {id: look_oblique, target_slots: [up, front], weight: 0.5}
    - {id: look_top, target_slots: [up], weight: 0.6}
  skills:
    - {id: flip_over, prompt: tip the bracket backwards over its heel so it lies on the back of its upright flange, moves: {up: back, back: down, down: front, front: up, left: left, right: right}}
    - {id: flip_back, prompt: tip the bracket forwards over its heel so it stands on the underside of its base flange, moves: {back: up, down: back, front: down, up: front, left: left, right: right}}
  configurations:
    - id: base-down
      assignment: {up: base_top, down: base_bottom, front: upright_front, back: upright_back, left: gusset_left, right: gusset_right}
    - id: upright-down
      assignment: {up: upright_front, down: upright_back, front: base_bottom, back: base_top, left: gusset_left, right: gusset_right}
