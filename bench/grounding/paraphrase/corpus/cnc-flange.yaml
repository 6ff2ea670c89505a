workpiece: cnc-flange
instructions:
  - text: "Check the diameter of bolt hole 2."
    required: [H2-DIA]
    style: reference
  - text: "Is H4 in position?"
    required: [H4-POS]
    style: reference
  - text: "The third bolt hole on the gasket end, is it located right?"
    required: [H3-POS]
    style: ordinal
  - text: "Measure centre to centre from hole 1 across to hole 3."
    required: [S-H13]
    style: synonym
  - text: "Check the bolt circle diameter, both pairs of opposite holes."
    required: [S-H13, S-H24]
    style: geometry
  - text: "Distance H2 to H4."
    required: [S-H24]
    style: terse
  - text: "Is the gasket end flat?"
    required: [A-FLAT]
    style: synonym
  - text: "O-ring end warped? yes/no"
    required: [B-FLAT]
    style: slang
  - text: "Any nicks or dings on the gasket face? They'll cut the gasket, so check how deep they are."
    required: [A-DENT]
    style: synonym
  - text: "Check the O-ring groove depth."
    required: [G1-DEPTH]
    style: synonym
  - text: "Groove on end B - width and length please."
    required: [G1-WID, G1-LEN]
    style: multi
  - text: "∥ 0.05 on the groove."
    required: [G1-PAR]
    style: gdt
  - text: "Check the seat depth of the counterbore on the O-ring end."
    required: [CB2-SEAT]
    style: geometry
  - text: "Counterbore on the gasket end: both diameters and the seat depth."
    required: [CB1-OD, CB1-ID, CB1-SEAT]
    style: multi
  - text: "Is the central counterbore on end A concentric with its bore? ◎ 0.1"
    required: [CB1-COAX]
    style: gdt
  - text: "Are the two test ports the same size as each other?"
    required: [P-CONS]
    style: synonym
  - text: "Diameter of test port P1 please."
    required: [P1-DIA]
    style: reference
  - text: "How big is the second port?"
    required: [P2-DIA]
    style: ordinal
  - text: "Do the centre bores at the two ends match each other in size?"
    required: [BORE-CONS]
    style: synonym
  - text: "Will it leak?"
    required: [A-FLAT, A-DENT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, P1-DIA, P2-DIA, P-CONS, B-FLAT]
    style: function
  - text: "Is this flange ready to go into the assembly?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H13, S-H24, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, A-DENT, CB2-ID, BORE-CONS]
    style: function
  - text: "Full conformance check, the customer wants a complete report."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H13, S-H24, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, A-DENT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, P1-DIA, P2-DIA, P-CONS, B-FLAT, BORE-CONS]
    style: whole
  - text: "Good to ship? Run everything on the print."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H13, S-H24, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, A-DENT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, P1-DIA, P2-DIA, P-CONS, B-FLAT, BORE-CONS]
    style: whole
  - text: "check flatnes on both ends"
    required: [A-FLAT, B-FLAT]
    style: typo
  - text: "diamter of all four bolt holes"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: typo
  - text: "chek the counterbor OD on end B"
    required: [CB2-OD]
    style: typo
  - text: "Could you please check whether the four bolt holes are in the right place? Thank you."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: polite
  - text: "Only the flatness of the O-ring end. Don't bother with anything else."
    required: [B-FLAT]
    style: terse
  - text: "Check the flatness of the end with the bolt circle and the depth of the groove."
    required: [A-FLAT, G1-DEPTH]
    style: multi
  - text: "The two holes above the counterbore on end B - measure both diameters."
    required: [P1-DIA, P2-DIA]
    style: geometry
  - text: "Bore diameter inside the counterbore on the end with the straight groove."
    required: [CB2-ID]
    style: geometry
  - text: "Gasket face: flat and undamaged?"
    required: [A-FLAT, A-DENT]
    style: terse
  - text: "Assembly keeps pinching the O-ring. Check the groove width and depth, and whether the groove sits parallel. That's all for now."
    required: [G1-WID, G1-DEPTH, G1-PAR]
    style: mixed
  - text: "⌖ and ⌀ on H1 and H2."
    required: [H1-POS, H2-POS, H1-DIA, H2-DIA]
    style: gdt
  - text: "The bolts won't line up with the mating flange. Check where the bolt holes are and the spacing across the circle."
    required: [H1-POS, H2-POS, H3-POS, H4-POS, S-H13, S-H24]
    style: function
  - text: "Big diameter of the counterbore on the end with the four bolt holes."
    required: [CB1-OD]
    style: geometry
  - text: "Seal counterbore on the O-ring end - check its outer diameter, its bore and how deep the seat is."
    required: [CB2-OD, CB2-ID, CB2-SEAT]
    style: multi
  - text: "H3 size and location"
    required: [H3-DIA, H3-POS]
    style: terse
  - text: "Hi, the O-ring groove on the B end - could you measure how long it is? Thanks a lot."
    required: [G1-LEN]
    style: polite
  - text: "Check the diameter of the little clocking hole on end A."
    refuse: true
    style: refusal
    why: the clocking hole K1 has no requirements
  - text: "Are the two test ports in the right place?"
    refuse: true
    style: refusal
    why: P1 and P2 have only diameter requirements, no position
  - text: "Check the outside diameter of the flange body."
    refuse: true
    style: refusal
    why: the mantle is not inspected, no requirement on the outer diameter
  - text: "Check for dents on the O-ring end."
    refuse: true
    style: refusal
    why: defect depth is only required on the gasket end (end A)
  - text: "Check the threads in the test ports."
    refuse: true
    style: refusal
    why: the sheet has no threads
  - text: "What's the surface finish on the gasket face? Needs to be Ra 1.6."
    refuse: true
    style: refusal
    why: no surface roughness requirement
  - text: "Check the O-ring groove depth and make sure the groove bottom is polished."
    refuse: true
    style: refusal
    why: polish / surface finish of the groove is not covered
  - text: "Is the counterbore on end B concentric with its bore?"
    refuse: true
    style: refusal
    why: only the end A counterbore CB1 has a coaxiality requirement
  - text: "Measure the distance between hole 1 and hole 2."
    refuse: true
    style: refusal
    why: spacing is only required for H1-H3 and H2-H4, not H1-H2
  - text: "Count the holes on end A and tell me how many there are."
    refuse: true
    style: refusal
    why: counting features is not an inspection requirement
