workpiece: cnc-manifold
instructions:
  - text: "Check the diameter of H1."
    required: [H1-DIA]
    style: reference
  - text: "Hole number 3 on the mounting face - is it in position?"
    required: [H3-POS]
    style: reference
  - text: "How big is the fourth hole on the mounting face?"
    required: [H4-DIA]
    style: ordinal
  - text: "Pitch between holes 1 and 2 on the mounting face."
    required: [S-H12]
    style: synonym
  - text: "Centre distance H2 to H3."
    required: [S-H23]
    style: terse
  - text: "Is the mounting face flat?"
    required: [A-FLAT]
    style: synonym
  - text: "sealing face warpage??"
    required: [B-FLAT]
    style: slang
  - text: "Any scratches or dents on the face with the seal groove? Need to know how deep they are."
    required: [B-DENT]
    style: synonym
  - text: "How tall is the step on the clamping face?"
    required: [S1-HEIGHT]
    style: synonym
  - text: "Central port on the mounting face: is the counterbore concentric with the bore?"
    required: [CB1-COAX]
    style: synonym
  - text: "Position of the counterbored port in the middle of the four holes."
    required: [CB1-POS]
    style: geometry
  - text: "Counterbore on the sealing face: outer dia, inner dia, seat depth."
    required: [CB2-OD, CB2-ID, CB2-SEAT]
    style: multi
  - text: "Is the port above the groove located properly?"
    required: [CB2-POS]
    style: geometry
  - text: "Groove on the sealing face - depth, width and length."
    required: [G1-DEPTH, G1-WID, G1-LEN]
    style: multi
  - text: "∥ on the groove, 0.05."
    required: [G1-PAR]
    style: gdt
  - text: "Do the port on the mounting face and the port on the sealing face have the same bore as each other?"
    required: [PORT-CONS]
    style: synonym
  - text: "Are the two counterbored seats on the clamping face equally deep?"
    required: [CB-CONS]
    style: synonym
  - text: "The third counterbore - seat depth only."
    required: [CB3-SEAT]
    style: ordinal
  - text: "CB4 position and bore size."
    required: [CB4-POS, CB4-ID]
    style: reference
  - text: "The single hole on the higher tread of the clamping face: diameter and position."
    required: [H5-DIA, H5-POS]
    style: geometry
  - text: "hole 5 dia"
    required: [H5-DIA]
    style: terse
  - text: "Pressure test failed on the last batch. Check everything the drawing lists for it being leak tight."
    required: [CB1-ID, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, B-FLAT, B-DENT, PORT-CONS]
    style: function
  - text: "Can we assemble it?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, A-FLAT, S1-HEIGHT, CB3-OD, CB3-ID, CB3-SEAT, CB3-POS, CB4-OD, CB4-ID, CB4-SEAT, CB4-POS, CB-CONS, H5-DIA, H5-POS]
    style: function
  - text: "Full conformance please."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, B-FLAT, B-DENT, PORT-CONS, S1-HEIGHT, CB3-OD, CB3-ID, CB3-SEAT, CB3-POS, CB4-OD, CB4-ID, CB4-SEAT, CB4-POS, CB-CONS, H5-DIA, H5-POS]
    style: whole
  - text: "First article on the new manifold - do the lot, every callout on the drawing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, B-FLAT, B-DENT, PORT-CONS, S1-HEIGHT, CB3-OD, CB3-ID, CB3-SEAT, CB3-POS, CB4-OD, CB4-ID, CB4-SEAT, CB4-POS, CB-CONS, H5-DIA, H5-POS]
    style: whole
  - text: "flatnes of the mounting face and the seat dept on CB1"
    required: [A-FLAT, CB1-SEAT]
    style: typo
  - text: "check the groove widht on face B"
    required: [G1-WID]
    style: typo
  - text: "Would you mind checking the counterbore diameters, outer and inner, on the two seats on the clamping face? Much appreciated."
    required: [CB3-OD, CB3-ID, CB4-OD, CB4-ID]
    style: polite
  - text: "Only the position of hole 2, nothing else."
    required: [H2-POS]
    style: terse
  - text: "Check the flatness of the face with the four holes and the height of the step."
    required: [A-FLAT, S1-HEIGHT]
    style: multi
  - text: "⌖ on all four holes of the mounting face."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: gdt
  - text: "The mating plate won't bolt onto the mounting face. Check the four holes for size and position, and the hole spacings."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23]
    style: function
  - text: "Clamping face: are the counterbores where they should be?"
    required: [CB3-POS, CB4-POS]
    style: synonym
  - text: "Cap screws in CB3 and CB4 sit proud. Check both seat depths and whether they match each other."
    required: [CB3-SEAT, CB4-SEAT, CB-CONS]
    style: mixed
  - text: "Outer diameter of the counterbore in the middle of the mounting face."
    required: [CB1-OD]
    style: geometry
  - text: "Inner diameter of the second counterbore."
    required: [CB2-ID]
    style: ordinal
  - text: "Both measured spacings on the bolt pattern, 1-2 and 2-3, please."
    required: [S-H12, S-H23]
    style: multi
  - text: "Good morning - could you confirm the counterbore on the sealing face is in the right position and its seat is deep enough? Thanks."
    required: [CB2-POS, CB2-SEAT]
    style: polite
  - text: "Check the diameter of the marker hole on face D."
    refuse: true
    style: refusal
    why: marker hole M1 has no requirements
  - text: "Is face F flat?"
    refuse: true
    style: refusal
    why: face F has no features and no requirements
  - text: "Check the flatness of the clamping face."
    refuse: true
    style: refusal
    why: no flatness requirement on the clamping face (face C)
  - text: "Any dents on the mounting face?"
    refuse: true
    style: refusal
    why: defect depth is only required on the sealing face (face B)
  - text: "Check the spacing between hole 3 and hole 4."
    refuse: true
    style: refusal
    why: spacing is only required for H1-H2 and H2-H3
  - text: "What's the hardness of the manifold block?"
    refuse: true
    style: refusal
    why: no hardness requirement
  - text: "Check the groove depth and the anodising on face B."
    refuse: true
    style: refusal
    why: anodising / coating is not covered by any requirement
  - text: "Check the M6 threads in the four holes on the mounting face."
    refuse: true
    style: refusal
    why: the sheet has no threads
  - text: "Is the port on the sealing face concentric with its counterbore?"
    refuse: true
    style: refusal
    why: only the mounting-face counterbore CB1 has a coaxiality requirement
  - text: "Measure the depth of hole 5."
    refuse: true
    style: refusal
    why: H5 has only diameter and position requirements, no depth
  - text: "Deburr the ports before they go to assembly."
    refuse: true
    style: refusal
    why: deburring is an operation, not an inspection
