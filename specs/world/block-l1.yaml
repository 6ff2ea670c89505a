# World entry of block L1: the 40 mm block with a bolt pattern (face_A), a seal groove and dented
# sealing land (face_B) and two counterbored screw seats (face_C); faces D, E, F are distinct
# markers. Five benchmark configurations, three of which (B-, D-, E-up) expose neither the
# mounting nor the clamping face; two tasks per family with different scopes, T5a and T5b span
# two faces each and so need reorientation between scans.
schema: frame-world/1
object: block-l1
family: cube
level: L1
description: 40 mm block, L1 reference morphology with three clearly distinct inspected faces
specification: block-l1
specimen: block-l1.specimen
configurations: [A-up.E-left, B-up.C-left, D-up.E-left, E-up.F-left, F-up.D-left]
tasks:
  - {id: T1a, family: T1, instruction: "Measure bolt hole 2.", concepts: [hole_2], scope: [H2-DIA, H2-POS], fail: H2-DIA}
  - {id: T1b, family: T1, instruction: "Measure counterbore 1 on the clamping side.", concepts: [counterbore_1],
     scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS], fail: CB1-COAX}
  - {id: T2a, family: T2, instruction: "Inspect the sealing face for dents and check its flatness.", concepts: [sealing_face],
     scope: [B-FLAT, B-DENT], fail: B-DENT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the mounting face.", concepts: [mounting_face], scope: [A-FLAT], fail: A-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the bolt spacing.", concepts: [bolt_spacing],
     scope: [H1-POS, H2-POS, H3-POS, S-H12, S-H23], fail: S-H12}
  - {id: T3b, family: T3, instruction: "Are the counterbore seats consistent in depth?", concepts: [seat_consistency],
     scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the mounting interface.", concepts: [mounting_interface],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT], fail: H3-POS}
  - {id: T4b, family: T4, instruction: "Check the whole seal interface.", concepts: [seal_interface],
     scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT], fail: G1-WID}
  - {id: T5a, family: T5, instruction: "Is this block ready for assembly?", concepts: [assembly_ready],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT,
             CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: CB2-OD}
  - {id: T5b, family: T5, instruction: "Will this block be leak tight once its cover is bolted on?", concepts: [leak_tight],
     scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS,
             H4-POS, S-H12, S-H23], fail: G1-DEPTH}
