# Benchmark world entry of the stepped block L2B: the L1 inspection roles (fastening
# counterbores, locating holes and riser step on the top face, guide grooves, sealing face) on a
# 46 x 44 x 32 mm block with a 6 mm riser and a second, non-inspected rebate step on the top face;
# the low back and end faces carry identical marker pairs, so the compiled LOOK set needs three
# views. Two tasks per family T1-T5; T5a and T5b span two faces (the episode reorients between
# scans).
schema: frame-world/1
object: stepped-l2b
family: stepped_block
level: L2B
description: shorter, deeper block with a 6 mm riser and a second (rebate) step on the top face; two identical-looking marker faces and a stepped bottom make three LOOKs necessary
specification: stepped-l2b
specimen: stepped-l2b.specimen
configurations: [D-up.A-left, E-up.F-left, A-up.B-left, B-up.E-left, C-up.D-left]
tasks:
  - {id: T1a, family: T1, instruction: "Measure counterbore 1 next to the datum corner.", concepts: [cbore_1], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS], fail: CB1-OD}
  - {id: T1b, family: T1, instruction: "Measure the riser between the high and the low tread.", concepts: [step], scope: [S1-HEIGHT], fail: S1-HEIGHT}
  - {id: T2a, family: T2, instruction: "Inspect the sealing face for dents and check its flatness.", concepts: [seal_face], scope: [C-FLAT, C-DENT], fail: C-DENT}
  - {id: T2b, family: T2, instruction: "How flat is the guide face?", concepts: [guide_face], scope: [B-FLAT], fail: B-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the pin spacing between the two locating holes.", concepts: [pin_spacing], scope: [H1-POS, H2-POS, H-SPACING], fail: H-SPACING}
  - {id: T3b, family: T3, instruction: "Verify the seat consistency of the two counterbores.", concepts: [seat_consistency], scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the fastening interface.", concepts: [fastening], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: CB1-COAX}
  - {id: T4b, family: T4, instruction: "Inspect the guideway of the slide.", concepts: [guideway], scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS], fail: G1-PAR}
  - {id: T5a, family: T5, instruction: "Is this part ready for assembly?", concepts: [assembly_ready], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS], fail: H2-DIA}
  - {id: T5b, family: T5, instruction: "Will it seal when the cover is screwed on?", concepts: [seal_ready], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, C-FLAT, C-DENT], fail: C-DENT}
