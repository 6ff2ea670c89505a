# World entry of the CNC manifold (CNC tier): the 40 mm manifold block with a bolt pattern around
# a counterbored supply port (face_A), a seal groove, counterbored return port and dented sealing
# land (face_B) and a stepped clamping face with two counterbored seats and a pilot hole
# (face_C); faces D, E, F are distinct markers. Five benchmark configurations, three of which
# (D-, E-, F-up) expose no inspected face; two tasks per family with different scopes; T3b, T5a
# and T5b span two faces each and so need reorientation between scans.
schema: frame-world/1
object: cnc-manifold
family: cnc
level: CNC
description: CNC-like 40 mm manifold block with mixed features on three faces (holes and a counterbore; groove, counterbore and dented land; step, counterbores and a hole)
specification: cnc-manifold
specimen: cnc-manifold.specimen
configurations: [A-up.E-left, C-up.F-left, D-up.A-left, E-up.B-left, F-up.C-left]
tasks:
  - {id: T1a, family: T1, instruction: "Measure the supply port on the mounting side.", concepts: [supply_port],
     scope: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS], fail: CB1-COAX}
  - {id: T1b, family: T1, instruction: "Check the step height on the clamping side.", concepts: [step], scope: [S1-HEIGHT], fail: S1-HEIGHT}
  - {id: T2a, family: T2, instruction: "Inspect the sealing face for dents and check its flatness.", concepts: [sealing_face],
     scope: [B-FLAT, B-DENT], fail: B-DENT}
  - {id: T2b, family: T2, instruction: "Check the flatness of the mounting face.", concepts: [mounting_face], scope: [A-FLAT], fail: A-FLAT}
  - {id: T3a, family: T3, instruction: "Verify the bolt spacing.", concepts: [bolt_spacing],
     scope: [H1-POS, H2-POS, H3-POS, S-H12, S-H23], fail: S-H23}
  - {id: T3b, family: T3, instruction: "Check the port consistency between the supply and return sides.", concepts: [port_consistency],
     scope: [CB1-ID, CB2-ID, PORT-CONS], fail: PORT-CONS}
  - {id: T4a, family: T4, instruction: "Inspect the clamping interface.", concepts: [clamp_interface],
     scope: [S1-HEIGHT, CB3-OD, CB3-ID, CB3-SEAT, CB3-POS, CB4-OD, CB4-ID, CB4-SEAT, CB4-POS, CB-CONS, H5-DIA, H5-POS], fail: CB4-OD}
  - {id: T4b, family: T4, instruction: "Check the whole seal interface.", concepts: [seal_interface],
     scope: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, B-FLAT, B-DENT], fail: G1-WID}
  - {id: T5a, family: T5, instruction: "Is this manifold ready for assembly?", concepts: [assembly_ready],
     scope: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, CB1-OD, CB1-ID, CB1-SEAT,
             CB1-COAX, CB1-POS, A-FLAT, S1-HEIGHT, CB3-OD, CB3-ID, CB3-SEAT, CB3-POS, CB4-OD, CB4-ID, CB4-SEAT, CB4-POS,
             CB-CONS, H5-DIA, H5-POS], fail: H4-POS}
  - {id: T5b, family: T5, instruction: "Will this manifold be leak tight once its cover is bolted on?", concepts: [leak_tight],
     scope: [CB1-ID, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, B-FLAT, B-DENT, PORT-CONS],
     fail: G1-DEPTH}
