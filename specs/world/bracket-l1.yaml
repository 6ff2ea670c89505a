# World entry of the L1 L-bracket: two stable rests (base-down scans the mounting face,
# upright-down the datum face) and two tasks per task family T1-T5.
schema: frame-world/1
object: bracket-l1
family: bracket
level: L1
description: L-bracket with a bolt pattern on the base flange and counterbored seats and a shallow groove on the upright; inspected faces clearly distinct
specification: bracket-l1
specimen: bracket-l1.specimen
configurations: [base-down, upright-down]
tasks:
  - {id: T1a, family: T1, instruction: "Measure mounting hole 2.", concepts: [hole_2], scope: [H2-DIA, H2-POS], fail: H2-DIA}
  - {id: T1b, family: T1, instruction: "Measure the shallow groove on the upright.", concepts: [groove], scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: G1-WID}
  - {id: T2a, family: T2, instruction: "Check the mounting face for flatness.", concepts: [mounting_face], scope: [M-FLAT], fail: M-FLAT}
  - {id: T2b, family: T2, instruction: "Inspect the datum face for dents and warp.", concepts: [datum_face], scope: [U-FLAT, U-DENT], fail: U-DENT}
  - {id: T3a, family: T3, instruction: "Verify the hole spacing of the bracket.", concepts: [hole_spacing], scope: [H1-POS, H2-POS, H-SPACING], fail: H-SPACING}
  - {id: T3b, family: T3, instruction: "Check the counterbore seat consistency.", concepts: [seat_consistency], scope: [CB1-SEAT, CB2-SEAT, CB-CONS], fail: CB-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the mounting flange.", concepts: [mounting_flange], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT], fail: H3-POS}
  - {id: T4b, family: T4, instruction: "Inspect the slot interface.", concepts: [slot_interface], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: CB1-COAX}
  - {id: T5a, family: T5, instruction: "Is the bracket ready for assembly?", concepts: [assembly_ready], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: G1-DEPTH}
  - {id: T5b, family: T5, instruction: "Check that the bracket is ready to bolt down.", concepts: [bolt_down], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS], fail: CB2-OD}
