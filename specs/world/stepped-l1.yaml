# Benchmark world entry of the stepped block L1: a 50 x 40 x 30 mm block with a 5 mm step on its
# top face (counterbores and locating holes on the high tread), a guide face with two grooves and
# a plain sealing face; every face looks clearly different. Two tasks per family T1-T5; T5a and
# T5b span two faces (the episode reorients between scans).
schema: frame-world/1
object: stepped-l1
family: stepped_block
level: L1
description: L1 stepped block, faces clearly distinct
specification: stepped-l1
specimen: stepped-l1.specimen
configurations: [D-up.E-left, A-up.C-left, B-up.F-left, C-up.A-left, E-up.D-left]
tasks:
  - {id: T1a, family: T1, instruction: "Measure counterbore 1 on the top face.", concepts: [cbore_1], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS], fail: CB1-SEAT}
  - {id: T1b, family: T1, instruction: "Check the step height of the stepped top face.", concepts: [step], scope: [S1-HEIGHT], fail: S1-HEIGHT}
  - {id: T2a, family: T2, instruction: "Inspect the sealing face for dents and check its flatness.", concepts: [seal_face], scope: [C-FLAT, C-DENT], fail: C-DENT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the guide face.", concepts: [guide_face], scope: [B-FLAT], fail: B-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the pin spacing between the two locating holes.", concepts: [pin_spacing], scope: [H1-POS, H2-POS, H-SPACING], fail: H-SPACING}
  - {id: T3b, family: T3, instruction: "Verify the seat consistency of the two counterbores.", concepts: [seat_consistency], scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the fastening interface.", concepts: [fastening], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: CB2-OD}
  - {id: T4b, family: T4, instruction: "Inspect the guideway of the slide.", concepts: [guideway], scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS], fail: G2-WID}
  - {id: T5a, family: T5, instruction: "Is this part ready for assembly?", concepts: [assembly_ready], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS], fail: S1-HEIGHT}
  - {id: T5b, family: T5, instruction: "Will it seal when the cover is screwed on?", concepts: [seal_ready], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, C-FLAT, C-DENT], fail: C-FLAT}
