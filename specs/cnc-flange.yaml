# CNC flange: the "CNC" tier's turned part, a D 50 x 30 mm adapter flange whose two end faces mix
# feature types (holes, counterbores, a groove, a dented land), with relations within and across
# the ends, declared groups and functions. Presentation and datum scheme as the cylinder family
# (specs/cylinder-l1.yaml).
# end_A (gasket face, bolted to the mating flange): a bolt circle of four blind 6 mm holes H1-H4
#   on PCD 32 (true position to A|B|C, both diagonal spacings), a central counterbored pilot
#   CB1 (coaxiality, seat depth), a small clocking hole K1 that fixes the rotation of the datum
#   frame, and the flat gasket land (flatness, dents).
# end_B (O-ring face, closed by a cover): a central counterbored seal bore CB2, a straight O-ring
#   groove G1 below it and two 6 mm test ports P1, P2 above it (diameters and their
#   consistency); flatness of the land.
# Relations across the ends: the pilot and seal bores CB1/CB2 must match in diameter. The curved
# mantle is a non-inspected region that a side LOOK can see. Faces are clearly distinct.
# Region frames: (u, v) in mm in the square circumscribing the disc, centre at (25, 25), w
# outward; datums on end_A are plane | axis of the circular boundary | clocking feature, end_B
# carries only location-free requirements and is framed by its plane.
schema: frame-spec/1
id: cnc-flange
title: CNC flange with bolt circle, pilot and seal counterbores, O-ring groove and test ports
family: cylinder
units: mm

concepts:
  - {id: hole_1, kind: feature, name: bolt hole 1, aliases: [hole 1, H1], requirements: [H1-DIA, H1-POS]}
  - {id: hole_2, kind: feature, name: bolt hole 2, aliases: [hole 2, H2], requirements: [H2-DIA, H2-POS]}
  - {id: hole_3, kind: feature, name: bolt hole 3, aliases: [hole 3, H3], requirements: [H3-DIA, H3-POS]}
  - {id: hole_4, kind: feature, name: bolt hole 4, aliases: [hole 4, H4], requirements: [H4-DIA, H4-POS]}
  - {id: pilot_bore, kind: feature, name: pilot counterbore, aliases: [pilot bore, centre counterbore, CB1], requirements: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX]}
  - {id: seal_bore, kind: feature, name: seal counterbore, aliases: [seal bore, CB2], requirements: [CB2-OD, CB2-ID, CB2-SEAT]}
  - {id: seal_groove, kind: feature, name: o-ring groove, aliases: [seal groove, o-ring slot, G1], requirements: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]}
  - {id: port_1, kind: feature, name: test port 1, aliases: [port 1, P1], requirements: [P1-DIA]}
  - {id: port_2, kind: feature, name: test port 2, aliases: [port 2, P2], requirements: [P2-DIA]}
  - {id: hole_spacing, kind: group, name: bolt hole spacing, aliases: [hole spacing, diagonal hole spacing, bolt spacing], requirements: [S-H13, S-H24]}
  - {id: bore_consistency, kind: group, name: bore consistency, aliases: [bore diameter consistency, matching bores], requirements: [BORE-CONS]}
  - {id: port_consistency, kind: group, name: port consistency, aliases: [matching ports, port diameter consistency], requirements: [P-CONS]}
  - {id: bolt_circle, kind: group, name: bolt circle, aliases: [bolt pattern, hole circle], includes: [hole_1, hole_2, hole_3, hole_4, hole_spacing]}
  - {id: port_pair, kind: group, name: port pair, aliases: [both ports, test port pair], includes: [port_1, port_2, port_consistency]}
  - {id: gasket_face, kind: region, name: gasket face, aliases: [gasket land, flange face, mounting face, end A], requirements: [A-FLAT, A-DENT]}
  - {id: oring_face, kind: region, name: o-ring face, aliases: [groove face, cover face, end B], requirements: [B-FLAT]}
  - {id: bolted_joint, kind: group, name: bolted joint, aliases: [bolting interface, gasket joint], includes: [bolt_circle, pilot_bore, gasket_face]}
  - {id: oring_seal, kind: group, name: o-ring seal, aliases: [seal interface, sealing interface, cover seal], includes: [seal_bore, seal_groove, oring_face]}
  - {id: assembly_ready, kind: function, name: ready for assembly, aliases: [ready to assemble, fit for assembly, assembly readiness], includes: [bolted_joint, bore_consistency]}
  - {id: leak_tight, kind: function, name: leak tight, aliases: [leak tightness, leak free, will it seal], includes: [oring_seal, gasket_face, port_pair]}
  - {id: full_conformance, kind: function, name: full conformance, aliases: [full inspection, all requirements, complete inspection], includes: [assembly_ready, leak_tight]}

regions:
  - {id: end_A, description: "circular gasket end with a central counterbore, a four-hole bolt circle and a small clocking hole", shape: circle, size_u_mm: 50, size_v_mm: 50, height_mm: 30, signature: {features: {counterbore: 1, hole: 5}, layout: bolt_circle}}
  - {id: end_B, description: "circular O-ring end with a central counterbore, a straight groove below it and two holes above it", shape: circle, size_u_mm: 50, size_v_mm: 50, height_mm: 30, signature: {features: {counterbore: 1, groove: 1, hole: 2}, layout: seal_groove_ports}}
  - {id: mantle, description: "plain curved mantle of the flange (unrolled), not inspected", size_u_mm: 157.1, size_v_mm: 30, height_mm: 50, signature: {features: {}, layout: plain_mantle}}

features:
  - {id: CB1, type: counterbore, region: end_A, center_u_mm: 25, center_v_mm: 25, outer_diameter_mm: 14, seat_depth_mm: 3, diameter_mm: 8, depth_mm: 9}
  - {id: H1, type: hole, region: end_A, center_u_mm: 41, center_v_mm: 25, diameter_mm: 6, depth_mm: 6}
  - {id: H2, type: hole, region: end_A, center_u_mm: 25, center_v_mm: 41, diameter_mm: 6, depth_mm: 6}
  - {id: H3, type: hole, region: end_A, center_u_mm: 9, center_v_mm: 25, diameter_mm: 6, depth_mm: 6}
  - {id: H4, type: hole, region: end_A, center_u_mm: 25, center_v_mm: 9, diameter_mm: 6, depth_mm: 6}
  - {id: K1, type: hole, region: end_A, center_u_mm: 35, center_v_mm: 35, diameter_mm: 3, depth_mm: 3}
  - {id: CB2, type: counterbore, region: end_B, center_u_mm: 25, center_v_mm: 25, outer_diameter_mm: 13, seat_depth_mm: 2.5, diameter_mm: 8, depth_mm: 8}
  - {id: G1, type: groove, region: end_B, center_u_mm: 25, center_v_mm: 11, length_mm: 16, width_mm: 3, depth_mm: 1.5, angle_deg: 0}
  - {id: P1, type: hole, region: end_B, center_u_mm: 12, center_v_mm: 33, diameter_mm: 6, depth_mm: 6}
  - {id: P2, type: hole, region: end_B, center_u_mm: 38, center_v_mm: 33, diameter_mm: 6, depth_mm: 6}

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
  - {id: S-H13, characteristic: spacing, relates: [H1-POS, H3-POS], nominal_mm: 32.0, tolerance_mm: 0.1}
  - {id: S-H24, characteristic: spacing, relates: [H2-POS, H4-POS], nominal_mm: 32.0, tolerance_mm: 0.1}
  - {id: CB1-OD, characteristic: outer_diameter, region: end_A, feature: CB1, nominal_mm: 14.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-ID, characteristic: inner_diameter, region: end_A, feature: CB1, nominal_mm: 8.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-SEAT, characteristic: seat_depth, region: end_A, feature: CB1, nominal_mm: 3.0, tolerance_mm: 0.05, datums: [A]}
  - {id: CB1-COAX, characteristic: coaxiality, region: end_A, feature: CB1, upper_limit_mm: 0.1, datums: [A, B, C]}
  - {id: A-FLAT, characteristic: flatness, region: end_A, upper_limit_mm: 0.04, datums: [A]}
  - {id: A-DENT, characteristic: defect_depth, region: end_A, upper_limit_mm: 0.15, datums: [A]}
  - {id: CB2-OD, characteristic: outer_diameter, region: end_B, feature: CB2, nominal_mm: 13.0, tolerance_mm: 0.05, datums: [D]}
  - {id: CB2-ID, characteristic: inner_diameter, region: end_B, feature: CB2, nominal_mm: 8.0, tolerance_mm: 0.05, datums: [D]}
  - {id: CB2-SEAT, characteristic: seat_depth, region: end_B, feature: CB2, nominal_mm: 2.5, tolerance_mm: 0.05, datums: [D]}
  - {id: G1-LEN, characteristic: groove_length, region: end_B, feature: G1, nominal_mm: 16.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-WID, characteristic: groove_width, region: end_B, feature: G1, nominal_mm: 3.0, tolerance_mm: 0.08, datums: [D]}
  - {id: G1-DEPTH, characteristic: groove_depth, region: end_B, feature: G1, nominal_mm: 1.5, tolerance_mm: 0.05, datums: [D]}
  - {id: G1-PAR, characteristic: parallelism, region: end_B, feature: G1, upper_limit_mm: 0.05, datums: [D]}
  - {id: P1-DIA, characteristic: diameter, region: end_B, feature: P1, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [D]}
  - {id: P2-DIA, characteristic: diameter, region: end_B, feature: P2, nominal_mm: 6.0, tolerance_mm: 0.05, datums: [D]}
  - {id: P-CONS, characteristic: consistency, relates: [P1-DIA, P2-DIA], upper_limit_mm: 0.05}
  - {id: B-FLAT, characteristic: flatness, region: end_B, upper_limit_mm: 0.04, datums: [D]}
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
    - {id: flip_over, prompt: flip the flange end over end so its lower end face comes up, moves: {up: down, down: up, side: side}}
  configurations:
    - id: A-up
      assignment: {up: end_A, down: end_B, side: mantle}
    - id: B-up
      assignment: {up: end_B, down: end_A, side: mantle}
