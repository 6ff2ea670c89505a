# Cylinder L2A: the cylinder family's L1 part changed into a thin flange disc D 50 x 12 mm
# (diameter/height ratio 4.2 instead of 1.6). L1 inspection roles are kept: end_A (mounting end)
# carries the pilot counterbore CB1, the bolt circle H1-H4 (PCD 32, now through holes) and the
# clocking hole K1; end_B (sealing end) carries the seal counterbore CB2, the seal groove G1 and
# is the sealing face. What changed vs L1 (global morphology and non-inspected features):
#   - thin disc: the four bolt holes go through, so their exits E1-E4 show on end_B;
#   - a non-inspected drive slot W1 is added on end_A (radial, at 225 deg);
#   - the seal groove G1 is moved to a radial position at 315 deg (between two hole exits) and
#     shortened to 10 mm; the dent sits at 135 deg.
# Both ends now show one counterbore, one groove and a ring of holes; they differ only by the
# clocking hole (5 vs 4 holes), so a VLM that miscounts by one confuses them. The top LOOK still
# separates them; side and oblique views are redundant alternatives.
# Region frames: (u, v) in mm in the square circumscribing the disc, centre (25, 25), w outward.
schema: frame-spec/1
id: cylinder-l2a
title: Cylinder L2A flange disc with bolt circle, pilot counterbore and sealing end
family: cylinder
units: mm

concepts:
  - {id: hole_1, kind: feature, name: bolt hole 1, aliases: [hole 1, H1], requirements: [H1-DIA, H1-POS]}
  - {id: hole_2, kind: feature, name: bolt hole 2, aliases: [hole 2, H2], requirements: [H2-DIA, H2-POS]}
  - {id: hole_3, kind: feature, name: bolt hole 3, aliases: [hole 3, H3], requirements: [H3-DIA, H3-POS]}
  - {id: hole_4, kind: feature, name: bolt hole 4, aliases: [hole 4, H4], requirements: [H4-DIA, H4-POS]}
  - {id: pilot_bore, kind: feature, name: pilot counterbore, aliases: [pilot bore, centre counterbore, CB1], requirements: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX]}
  - {id: seal_bore, kind: feature, name: seal counterbore, aliases: [seal bore, CB2], requirements: [CB2-OD, CB2-ID, CB2-SEAT]}
  - {id: seal_groove, kind: feature, name: seal groove, aliases: [o-ring groove, o-ring slot, G1], requirements: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]}
  - {id: hole_spacing, kind: group, name: diagonal hole spacing, aliases: [hole spacing, bolt hole spacing], requirements: [BC-SPACING]}
  - {id: bore_consistency, kind: group, name: bore consistency, aliases: [bore diameter consistency, matching bores], requirements: [BORE-CONS]}
  - {id: bolt_circle, kind: group, name: bolt circle, aliases: [bolt pattern, hole circle], includes: [hole_1, hole_2, hole_3, hole_4, hole_spacing]}
  - {id: mounting_face, kind: region, name: mounting face, aliases: [flange face, mounting end, end A], requirements: [A-FLAT]}
  - {id: sealing_face, kind: region, name: sealing face, aliases: [seal face, sealing end, end B], requirements: [B-FLAT, B-DENT]}
  - {id: sealing_interface, kind: group, name: sealing interface, aliases: [seal interface, seal joint], includes: [seal_bore, seal_groove, sealing_face]}
  - {id: assembly_ready, kind: function, name: ready for assembly, aliases: [ready to assemble, fit for assembly, assembly readiness], includes: [bolt_circle, pilot_bore, mounting_face]}
  - {id: leak_tight, kind: function, name: leak tight, aliases: [leak tightness, leak free, will it seal], includes: [sealing_interface, bore_consistency]}
  - {id: full_conformance, kind: function, name: full conformance, aliases: [full inspection, all requirements, complete inspection], includes: [assembly_ready, leak_tight]}

regions:
  - {id: end_A, description: "circular mounting end of the disc: central counterbore, four through bolt holes, a clocking hole and a drive slot", shape: circle, size_u_mm: 50, size_v_mm: 50, height_mm: 12, signature: {features: {counterbore: 1, groove: 1, hole: 5}, layout: bolt_circle}}
  - {id: end_B, description: "circular sealing end of the disc: central counterbore, the four bolt-hole exits and a radial seal groove", shape: circle, size_u_mm: 50, size_v_mm: 50, height_mm: 12, signature: {features: {counterbore: 1, groove: 1, hole: 4}, layout: bolt_circle}}
  - {id: mantle, description: "plain narrow rim of the disc (unrolled), not inspected", size_u_mm: 157.1, size_v_mm: 12, height_mm: 50, signature: {features: {}, layout: plain_rim}}

features:
  - {id: CB1, type: counterbore, region: end_A, center_u_mm: 25, center_v_mm: 25, outer_diameter_mm: 14, seat_depth_mm: 3, diameter_mm: 8, depth_mm: 8}
  - {id: H1, type: hole, region: end_A, center_u_mm: 41, center_v_mm: 25, diameter_mm: 6}
  - {id: H2, type: hole, region: end_A, center_u_mm: 25, center_v_mm: 41, diameter_mm: 6}
  - {id: H3, type: hole, region: end_A, center_u_mm: 9, center_v_mm: 25, diameter_mm: 6}
  - {id: H4, type: hole, region: end_A, center_u_mm: 25, center_v_mm: 9, diameter_mm: 6}
  - {id: K1, type: hole, region: end_A, center_u_mm: 35, center_v_mm: 35, diameter_mm: 3, depth_mm: 3}
  - {id: W1, type: groove, region: end_A, center_u_mm: 14.04, center_v_mm: 14.04, length_mm: 9, width_mm: 3, depth_mm: 1, angle_deg: 45}
  - {id: CB2, type: counterbore, region: end_B, center_u_mm: 25, center_v_mm: 25, outer_diameter_mm: 13, seat_depth_mm: 2.5, diameter_mm: 8, depth_mm: 7}
  - {id: E1, type: hole, region: end_B, center_u_mm: 41, center_v_mm: 25, diameter_mm: 6}
  - {id: E2, type: hole, region: end_B, center_u_mm: 25, center_v_mm: 41, diameter_mm: 6}
  - {id: E3, type: hole, region: end_B, center_u_mm: 9, center_v_mm: 25, diameter_mm: 6}
  - {id: E4, type: hole, region: end_B, center_u_mm: 25, center_v_mm: 9, diameter_mm: 6}
  - {id: G1, type: groove, region: end_B, center_u_mm: 35.96, center_v_mm: 14.04, length_mm: 10, width_mm: 3, depth_mm: 1.5, angle_deg: -45}

datums:
  - {id: A, primitive: plane, region: end_A}
  - {id: B, primitive: axis, region: end_A}
  - {id: C, primitive: feature, region: end_A, feature: K1}
  - {id: D, primitive: plane, region: end_B}

requirements:
  - {id: H1-DIA, characteristic: diameter, region: end_A, feature: H1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: H2-DIA, characteristic: diameter, region: end_A, feature: H2, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: H3-DIA, characteristic: diameter, region: end_A, feature: H3, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: H4-DIA, characteristic: diameter, region: end_A, feature: H4, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [A]}
  - {id: H1-POS, characteristic: true_position, region: end_A, feature: H1, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: H2-POS, characteristic: true_position, region: end_A, feature: H2, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: H3-POS, characteristic: true_position, region: end_A, feature: H3, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: H4-POS, characteristic: true_position, region: end_A, feature: H4, upper_limit_mm: 0.12, datums: [A, B, C]}
  - {id: BC-SPACING, characteristic: spacing, relates: [H1-POS, H3-POS], nominal_mm: 32.0, tolerance_mm: 0.1}
  - {id: CB1-OD, characteristic: outer_diameter, region: end_A, feature: CB1, nominal_mm: 14.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-ID, characteristic: inner_diameter, region: end_A, feature: CB1, nominal_mm: 8.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-SEAT, characteristic: seat_depth, region: end_A, feature: CB1, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-COAX, characteristic: coaxiality, region: end_A, feature: CB1, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: A-FLAT, characteristic: flatness, region: end_A, upper_limit_mm: 0.04, datums: [A]}
  - {id: CB2-OD, characteristic: outer_diameter, region: end_B, feature: CB2, nominal_mm: 13.0, tolerance_mm: 0.05, datums: [D]}
  - {id: CB2-ID, characteristic: inner_diameter, region: end_B, feature: CB2, nominal_mm: 8.0, tolerance_mm: 0.05, datums: [D]}
  - {id: CB2-SEAT, characteristic: seat_depth, region: end_B, feature: CB2, nominal_mm: 2.5, tolerance_mm: 0.05, datums: [D]}
  - {id: G1-LEN, characteristic: groove_length, region: end_B, feature: G1, nominal_mm: 10.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-WID, characteristic: groove_width, region: end_B, feature: G1, nominal_mm: 3.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-DEPTH, characteristic: groove_depth, region: end_B, feature: G1, nominal_mm: 1.5, tolerance_mm: 0.05, datums: [D]}
  - {id: G1-PAR, characteristic: parallelism, region: end_B, feature: G1, upper_limit_mm: 0.05, datums: [D]}
  - {id: B-FLAT, characteristic: flatness, region: end_B, upper_limit_mm: 0.04, datums: [D]}
  - {id: B-DENT, characteristic: defect_depth, region: end_B, upper_limit_mm: 0.15, datums: [D]}
  - {id: BORE-CONS, characteristic: consistency, relates: [CB1-ID, CB2-ID], upper_limit_mm: 0.05}

verdict_rule: {type: all_conform}

presentation:
  slots: [up, down, side]
  scan_slots: [up]
  looks:
    - {id: look_top, target_slots: [up], weight: 1.0}
    - {id: look_side, target_slots: [side], weight: 0.8}
    - {id: look_oblique, target_slots: [up, side], weight: 0.7}
  skills:
    - {id: flip_over, prompt: flip the disc over so its lower end face comes up, moves: {up: down, down: up, side: side}}
  configurations:
    - id: A-up
      assignment: {up: end_A, down: end_B, side: mantle}
    - id: B-up
      assignment: {up: end_B, down: end_A, side: mantle}
