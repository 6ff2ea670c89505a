# World entry of the L2A L-bracket (unequal legs, cable holes and a relief groove that make its
# inspected faces look alike): the two stable rests and two tasks per task family T1-T5.
schema: frame-world/1
object: bracket-l2a
family: bracket
level: L2A
description: unequal legs (thicker, deeper base; taller, thinner upright) and extra non-inspected cable holes and relief groove, so both inspected faces show holes and a groove; L1 inspection roles kept
specification: bracket-l2a
specimen: bracket-l2a.specimen
configurations: [base-down, upright-down]
tasks:
  - {id: T1a, family: T1, instruction: "Measure mounting hole 3.", concepts: [hole_3], scope: [H3-DIA, H3-POS], fail: H3-DIA}
  - {id: T1b, family: T1, instruction: "Measure counterbore 2 on the upright.", concepts: [counterbore_2], scope: [CB2-OD, CB2-ID, CB2-SEAT, CB2-POS], fail: CB2-SEAT}
  - {id: T2a, family: T2, instruction: "Is the mounting face flat enough?", concepts: [mounting_face], scope: [M-FLAT], fail: M-FLAT}
  - {id: T2b, family: T2, instruction: "Look for dents on the datum face and check its form.", concepts: [datum_face], scope: [U-FLAT, U-DENT], fail: U-DENT}
  - {id: T3a, family: T3, instruction: "Verify the hole spacing of the bracket.", concepts: [hole_spacing], scope: [H1-POS, H2-POS, H-SPACING], fail: H-SPACING}
  - {id: T3b, family: T3, instruction: "Check the seat depth consistency of the screw seats.", concepts: [seat_consistency], scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the bolt pattern.", concepts: [bolt_pattern], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING], fail: H4-POS}
  - {id: T4b, family: T4, instruction: "Inspect the slot interface.", concepts: [slot_interface], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: G1-PAR}
  - {id: T5a, family: T5, instruction: "Is the bracket ready for assembly?", concepts: [assembly_ready], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: CB1-COAX}
  - {id: T5b, family: T5, instruction: "Check that the bracket is ready to bolt down.", concepts: [bolt_down], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: H2-DIA}
