# Benchmark world entry of the cylinder L2B: the L1 cylinder as a tall hub D 50 x 48 mm with a
# wrench collar next to end_A (mantle split into collar and shank bands), extra non-inspected
# screw counterbores and a vent hole on end_B, a drive slot on end_A and a moved seal groove;
# no square top LOOK (mantle-band and oblique views only). Same roles and task families as L1;
# T3b and T5b span both ends.
schema: frame-world/1
object: cylinder-l2b
family: cylinder
level: L2B
description: tall collared hub D 50 x 48 (vs 48 x 30), mantle split into collar and shank bands, screw counterbores and vent hole added on end_B, drive slot on end_A, seal groove moved, no square top LOOK (collar/shank band views and an oblique end+band view)
specification: cylinder-l2b
specimen: cylinder-l2b.specimen
configurations: [A-up, B-up]
tasks:
  - {id: T1a, family: T1, instruction: "Measure bolt hole 4 of the hub.", concepts: [hole_4], scope: [H4-DIA, H4-POS], fail: H4-POS}
  - {id: T1b, family: T1, instruction: "Measure the seal counterbore.", concepts: [seal_bore], scope: [CB2-OD, CB2-ID, CB2-SEAT], fail: CB2-SEAT}
  - {id: T2a, family: T2, instruction: "Check the sealing face for dents and flatness.", concepts: [sealing_face], scope: [B-FLAT, B-DENT], fail: B-FLAT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the mounting face.", concepts: [mounting_face], scope: [A-FLAT], fail: A-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the diagonal hole spacing against its true positions.", concepts: [hole_spacing], scope: [BC-SPACING, H1-POS, H3-POS], fail: BC-SPACING}
  - {id: T3b, family: T3, instruction: "Check the bore consistency between the two ends of the hub.", concepts: [bore_consistency], scope: [BORE-CONS, CB1-ID, CB2-ID], fail: CB2-ID}
  - {id: T4a, family: T4, instruction: "Inspect the whole bolt circle.", concepts: [bolt_circle], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING], fail: H1-DIA}
  - {id: T4b, family: T4, instruction: "Inspect the sealing interface.", concepts: [sealing_interface], scope: [CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT], fail: G1-PAR}
  - {id: T5a, family: T5, instruction: "Is the hub ready for assembly?", concepts: [assembly_ready], scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT], fail: CB1-ID}
  - {id: T5b, family: T5, instruction: "Will the hub be leak tight when installed?", concepts: [leak_tight], scope: [CB1-ID, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS], fail: G1-LEN}
