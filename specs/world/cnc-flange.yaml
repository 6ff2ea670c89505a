# World entry of the CNC flange (CNC tier): the D 50 x 30 mm turned flange with a bolt circle,
# counterbored pilot, clocking hole and dented gasket land on end_A and a counterbored seal bore,
# O-ring groove and two test ports on end_B. Presented end_A up or end_B up; flip_over turns it
# end over end. Tasks T3b, T5a and T5b span both ends.
schema: frame-world/1
object: cnc-flange
family: cnc
level: CNC
description: CNC-like turned flange D 50 x 30 with mixed features on both ends (bolt circle, pilot counterbore and dented gasket land; seal counterbore, O-ring groove and test ports)
specification: cnc-flange
specimen: cnc-flange.specimen
configurations: [A-up, B-up]
tasks:
  - {id: T1a, family: T1, instruction: "Measure bolt hole 3 on the flange.", concepts: [hole_3], scope: [H3-DIA, H3-POS], fail: H3-DIA}
  - {id: T1b, family: T1, instruction: "Measure the o-ring groove.", concepts: [seal_groove], scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: G1-WID}
  - {id: T2a, family: T2, instruction: "Check the gasket face for dents and flatness.", concepts: [gasket_face], scope: [A-FLAT, A-DENT], fail: A-DENT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the o-ring face.", concepts: [oring_face], scope: [B-FLAT], fail: B-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the bolt hole spacing against the true positions.", concepts: [hole_spacing],
     scope: [H1-POS, H2-POS, H3-POS, H4-POS, S-H13, S-H24], fail: S-H24}
  - {id: T3b, family: T3, instruction: "Check the bore consistency between the two ends.", concepts: [bore_consistency],
     scope: [CB1-ID, CB2-ID, BORE-CONS], fail: BORE-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the bolted joint.", concepts: [bolted_joint],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H13, S-H24, CB1-OD, CB1-ID, CB1-SEAT,
             CB1-COAX, A-FLAT, A-DENT], fail: CB1-COAX}
  - {id: T4b, family: T4, instruction: "Inspect the o-ring seal.", concepts: [oring_seal],
     scope: [CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT], fail: CB2-SEAT}
  - {id: T5a, family: T5, instruction: "Is this flange ready for assembly?", concepts: [assembly_ready],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H13, S-H24, CB1-OD, CB1-ID, CB1-SEAT,
             CB1-COAX, A-FLAT, A-DENT, CB2-ID, BORE-CONS], fail: H4-POS}
  - {id: T5b, family: T5, instruction: "Will the flange be leak tight on both ends?", concepts: [leak_tight],
     scope: [A-FLAT, A-DENT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, P1-DIA, P2-DIA, P-CONS, B-FLAT],
     fail: P-CONS}
