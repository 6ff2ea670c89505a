# World entry of the L2B gusseted L-bracket (end gussets add two end faces and LOOKs; the front
# view must tell the datum face from a base underside one groove apart): the two stable rests
# and two tasks per task family T1-T5.
schema: frame-world/1
object: bracket-l2b
family: bracket
level: L2B
description: end gussets add two non-inspected end faces and LOOKs and shade the straight-down view; deeper, thinner base and thicker upright swap the scan heights; a look-alike base underside; L1 inspection roles kept
specification: bracket-l2b
specimen: bracket-l2b.specimen
configurations: [base-down, upright-down]
tasks:
  - {id: T1a, family: T1, instruction: "Measure mounting hole 1.", concepts: [hole_1], scope: [H1-DIA, H1-POS], fail: H1-POS}
  - {id: T1b, family: T1, instruction: "Measure counterbore 1.", concepts: [counterbore_1], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS], fail: CB1-ID}
  - {id: T2a, family: T2, instruction: "Check the flatness of the mounting surface.", concepts: [mounting_face], scope: [M-FLAT], fail: M-FLAT}
  - {id: T2b, family: T2, instruction: "Inspect the clamping face for dents and flatness.", concepts: [datum_face], scope: [U-FLAT, U-DENT], fail: U-DENT}
  - {id: T3a, family: T3, instruction: "Verify the bolt spacing between the first two holes.", concepts: [hole_spacing], scope: [H1-POS, H2-POS, H-SPACING], fail: H-SPACING}
  - {id: T3b, family: T3, instruction: "Check the counterbore seat consistency.", concepts: [seat_consistency], scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the mounting flange.", concepts: [mounting_flange], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT], fail: H4-DIA}
  - {id: T4b, family: T4, instruction: "Inspect the clamp interface.", concepts: [slot_interface], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: G1-LEN}
  - {id: T5a, family: T5, instruction: "Is the bracket ready to assemble?", concepts: [assembly_ready], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: M-FLAT}
  - {id: T5b, family: T5, instruction: "Check that the bracket is ready to bolt down.", concepts: [bolt_down], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: CB2-POS}
