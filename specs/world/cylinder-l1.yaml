# Benchmark world entry of the cylinder L1 (D 48 x 30 mm): bolt circle, pilot counterbore and
# clocking hole on end_A, seal counterbore, seal groove and the sealing face on end_B. Presented
# end_A up or end_B up; flip_over turns it end over end. Tasks T3b and T5b span both ends.
schema: frame-world/1
object: cylinder-l1
family: cylinder
level: L1
description: baseline cylinder D 48 x 30 with clearly distinct end faces
specification: cylinder-l1
specimen: cylinder-l1.specimen
configurations: [A-up, B-up]
tasks:
  - {id: T1a, family: T1, instruction: "Measure bolt hole 2 on the cylinder.", concepts: [hole_2], scope: [H2-DIA, H2-POS], fail: H2-DIA}
  - {id: T1b, family: T1, instruction: "Measure the seal groove.", concepts: [seal_groove], scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR], fail: G1-WID}
  - {id: T2a, family: T2, instruction: "Check the sealing face for dents and flatness.", concepts: [sealing_face], scope: [B-FLAT, B-DENT], fail: B-DENT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the mounting face.", concepts: [mounting_face], scope: [A-FLAT], fail: A-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the diagonal hole spacing against its true positions.", concepts: [hole_spacing], scope: [BC-SPACING, H1-POS, H3-POS], fail: BC-SPACING}
  - {id: T3b, family: T3, instruction: "Check the bore consistency between the two ends.", concepts: [bore_consistency], scope: [BORE-CONS, CB1-ID, CB2-ID], fail: CB2-ID}
  - {id: T4a, family: T4, instruction: "Inspect the whole bolt circle.", concepts: [bolt_circle], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING], fail: H4-POS}
  - {id: T4b, family: T4, instruction: "Inspect the sealing interface.", concepts: [sealing_interface], scope: [CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT], fail: CB2-SEAT}
  - {id: T5a, family: T5, instruction: "Is this cylinder ready for assembly?", concepts: [assembly_ready], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT], fail: CB1-COAX}
  - {id: T5b, family: T5, instruction: "Will the cylinder be leak tight when installed?", concepts: [leak_tight], scope: [CB1-ID, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS], fail: G1-DEPTH}
