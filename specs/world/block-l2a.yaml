# World entry of block L2A: the block family with changed global morphology, a 50 x 40 x 30 mm
# rectangular block presented with its longest horizontal edge east-west (12 legal
# configurations), L1 inspection roles kept (face_A bolt pattern, face_B seal groove and dented
# land, face_C counterbored screw seats) and look-alike marker faces. Five benchmark
# configurations; D-, F- and E-up expose no inspected face; T5a and T5b span two faces each.
schema: frame-world/1
object: block-l2a
family: cube
level: L2A
description: 50 x 40 x 30 mm rectangular block (12 legal configurations, turn_around skill added) with look-alike marker faces (three vs four holes, marker slot vs seal groove, plain holes vs counterbores)
specification: block-l2a
specimen: block-l2a.specimen
configurations: [A-up.E-left, C-up.B-left, D-up.C-left, F-up.E-left, E-up.D-left]
tasks:
  - {id: T1a, family: T1, instruction: "Measure bolt hole 3 at the far corner.", concepts: [hole_3], scope: [H3-DIA, H3-POS], fail: H3-DIA}
  - {id: T1b, family: T1, instruction: "Measure counterbore 2.", concepts: [counterbore_2],
     scope: [CB2-OD, CB2-ID, CB2-SEAT, CB2-POS], fail: CB2-ID}
  - {id: T2a, family: T2, instruction: "Check the sealing face for dents and form.", concepts: [sealing_face],
     scope: [B-FLAT, B-DENT], fail: B-DENT}
  - {id: T2b, family: T2, instruction: "How flat is the mounting face?", concepts: [mounting_face], scope: [A-FLAT], fail: A-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the bolt spacing of the long block.", concepts: [bolt_spacing],
     scope: [H1-POS, H2-POS, H3-POS, S-H12, S-H23], fail: S-H12}
  - {id: T3b, family: T3, instruction: "Are the counterbore seats consistent in depth?", concepts: [seat_consistency],
     scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the mounting interface.", concepts: [mounting_interface],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT], fail: H2-POS}
  - {id: T4b, family: T4, instruction: "Check the whole seal interface.", concepts: [seal_interface],
     scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT], fail: G1-PAR}
  - {id: T5a, family: T5, instruction: "Is this block ready for assembly?", concepts: [assembly_ready],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT,
             CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: CB1-ID}
  - {id: T5b, family: T5, instruction: "Will this block be leak tight once its cover is bolted on?", concepts: [leak_tight],
     scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS,
             H4-POS, S-H12, S-H23], fail: G1-LEN}
