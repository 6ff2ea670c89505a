# Benchmark world entry of the cylinder L2A: the L1 cylinder as a thin flange disc D 50 x 12 mm
# with through bolt holes (their exits show on end_B), an added drive slot on end_A and a moved
# seal groove, so both ends look alike (one counterbore, one groove, 5 vs 4 holes). Same roles
# and task families as L1; tasks T3b and T5b span both ends.
schema: frame-world/1
object: cylinder-l2a
family: cylinder
level: L2A
description: thin flange disc D 50 x 12 (vs 48 x 30), through bolt holes whose exits show on end_B, extra drive slot on end_A, seal groove moved; ends differ only by one hole
specification: cylinder-l2a
specimen: cylinder-l2a.specimen
configurations: [A-up, B-up]
tasks:
  - {id: T1a, family: T1, instruction: "Measure bolt hole 3 of the flange disc.", concepts: [hole_3], scope: [H3-DIA, H3-POS], fail: H3-DIA}
  - {id: T1b, family: T1, instruction: "Measure the pilot counterbore.", concepts: [pilot_bore], scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX], fail: CB1-SEAT}
  - {id: T2a, family: T2, instruction: "Check the sealing face for dents and flatness.", concepts: [sealing_face], scope: [B-FLAT, B-DENT], fail: B-DENT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the flange face.", concepts: [mounting_face], scope: [A-FLAT], fail: A-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the diagonal hole spacing against its true positions.", concepts: [hole_spacing], scope: [BC-SPACING, H1-POS, H3-POS], fail: H3-POS}
  - {id: T3b, family: T3, instruction: "Check the bore consistency between the two ends of the disc.", concepts: [bore_consistency], scope: [BORE-CONS, CB1-ID, CB2-ID], fail: CB1-ID}
  - {id: T4a, family: T4, instruction: "Inspect the whole bolt circle.", concepts: [bolt_circle], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING], fail: H2-DIA}
  - {id: T4b, family: T4, instruction: "Inspect the sealing interface.", concepts: [sealing_interface], scope: [CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT], fail: G1-LEN}
  - {id: T5a, family: T5, instruction: "Is the flange disc ready for assembly?", concepts: [assembly_ready], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT], fail: CB1-OD}
  - {id: T5b, family: T5, instruction: "Will the disc be leak tight when installed?", concepts: [leak_tight], scope: [CB1-ID, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS], fail: CB2-OD}
