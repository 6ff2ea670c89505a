# World entry of block L2B: the chamfered 40 mm block with moved and added features (pilot hole,
# second dent, markers on every other face) and look-alike faces, L1 inspection roles kept
# (face_A bolt pattern, face_B seal groove and dented land, face_C counterbored screw seats).
# Five benchmark configurations; E-, D- and F-up expose no inspected face; T5a and T5b span two
# faces each.
schema: frame-world/1
object: block-l2b
family: cube
level: L2B
description: chamfered 40 mm block with moved features, an added pilot hole and dent, and marker faces that resemble the inspected ones (five vs four holes, marker slot vs seal groove, plain holes vs counterbores)
specification: block-l2b
specimen: block-l2b.specimen
configurations: [C-up.A-left, E-up.D-left, B-up.F-left, D-up.C-left, F-up.B-left]
tasks:
  - {id: T1a, family: T1, instruction: "Measure bolt hole 4 next to the pilot.", concepts: [hole_4], scope: [H4-DIA, H4-POS], fail: H4-POS}
  - {id: T1b, family: T1, instruction: "Measure counterbore 1.", concepts: [counterbore_1],
     scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS], fail: CB1-OD}
  - {id: T2a, family: T2, instruction: "Look for dents on the sealing face and check how flat it is.", concepts: [sealing_face],
     scope: [B-FLAT, B-DENT], fail: B-DENT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the mounting face.", concepts: [mounting_face], scope: [A-FLAT], fail: A-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the bolt spacing.", concepts: [bolt_spacing],
     scope: [H1-POS, H2-POS, H3-POS, S-H12, S-H23], fail: S-H23}
  - {id: T3b, family: T3, instruction: "Are the counterbore seats consistent in depth?", concepts: [seat_consistency],
     scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the mounting interface.", concepts: [mounting_interface],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT], fail: H1-DIA}
  - {id: T4b, family: T4, instruction: "Check the whole seal interface.", concepts: [seal_interface],
     scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT], fail: G1-DEPTH}
  - {id: T5a, family: T5, instruction: "Is the block ready for assembly?", concepts: [assembly_ready],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT,
             CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: CB1-COAX}
  - {id: T5b, family: T5, instruction: "Will the block stay leak tight under its bolted cover?", concepts: [leak_tight],
     scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS,
             H4-POS, S-H12, S-H23], fail: G1-WID}
