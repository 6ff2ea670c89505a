workpiece: bracket-l2a
instructions:
  - text: "Hole 1 - is it where the drawing says?"
    required: [H1-POS]
    style: reference
  - text: "Measure the bore size on H4."
    required: [H4-DIA]
    style: synonym
  - text: "Check the thick base for bow, on the inner face with the mounting holes."
    required: [M-FLAT]
    style: synonym
  - text: "Is the inside face of the tall upright planar within tolerance?"
    required: [U-FLAT]
    style: synonym
  - text: "Look for nicks and gouges on the inside of the upright, the face with the counterbored seats."
    required: [U-DENT]
    style: synonym
  - text: "H1-H2 pitch."
    required: [H-SPACING]
    style: terse
  - text: "We're about to bolt this bracket to the frame. Is it OK to bolt down?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Is it ready to go into the assembly?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: function
  - text: "Check everything on the print."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, U-FLAT, U-DENT]
    style: whole
  - text: "Groove under the counterbored seats (not the relief groove on the base!) - width and length."
    required: [G1-WID, G1-LEN]
    style: geometry
  - text: "How deep is the shallow groove on the upright?"
    required: [G1-DEPTH]
    style: synonym
  - text: "∥ on G1"
    required: [G1-PAR]
    style: gdt
  - text: "⌀ of all four mounting holes plus ⌖ of each one."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS]
    style: gdt
  - text: "Check that counterbore 1 runs true, bore and counterbore on the same axis."
    required: [CB1-COAX]
    style: synonym
  - text: "The second counterbored seat: bore diameter, counterbore diameter and seat depth."
    required: [CB2-ID, CB2-OD, CB2-SEAT]
    style: ordinal
  - text: "First counterbore - how deep is the seat?"
    required: [CB1-SEAT]
    style: ordinal
  - text: "Third mounting hole, diameter and position."
    required: [H3-DIA, H3-POS]
    style: ordinal
  - text: "Are both counterbore seats cut to the same depth?"
    required: [CB-CONS]
    style: synonym
  - text: "Check the positions of the two counterbores on the upright."
    required: [CB1-POS, CB2-POS]
    style: synonym
  - text: "Check the flatness of the base flange's inner face and the width of the groove below the counterbores."
    required: [M-FLAT, G1-WID]
    style: multi
  - text: "Plese check the posiiton of hole 2 and the flatnes of the upright"
    required: [H2-POS, U-FLAT]
    style: typo
  - text: "counterbor OD on CB1"
    required: [CB1-OD]
    style: typo
  - text: "Good morning, would you be so kind as to measure the diameters of the mounting holes on the base? Thanks in advance."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: polite
  - text: "The base hole diagonally opposite H2 - is it the right size?"
    required: [H4-DIA]
    style: geometry
  - text: "The counterbored seat 30 mm across from CB1 - check it's in position."
    required: [CB2-POS]
    style: geometry
  - text: "The mounting hole 34 mm from H1 in the same row: position please."
    required: [H2-POS]
    style: geometry
  - text: "All checks on the inner face of the base flange."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT]
    style: geometry
  - text: "Everything called out on the upright's inner face."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, U-FLAT, U-DENT]
    style: geometry
  - text: "Bolt holes in the base: positions and the 34 mm spacing."
    required: [H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING]
    style: multi
  - text: "CB1 and CB2 inner diameters only."
    required: [CB1-ID, CB2-ID]
    style: terse
  - text: "Will the socket head screws sit at the right depth in the counterbores? Check both seats."
    required: [CB1-SEAT, CB2-SEAT]
    style: function
  - text: "Base holes sloppy? See if any are drilled oversize."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: slang
  - text: "Is the groove on the upright within spec? All four callouts on it."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: multi
  - text: "CB1: OD, ID, seat, coax, position."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS]
    style: terse
  - text: "Inspect the position of hole H3 only; the diameter was already checked."
    required: [H3-POS]
    style: reference
  - text: "QE request: upright face flatness, the dent check on it, and coaxiality of the first counterbore."
    required: [U-FLAT, U-DENT, CB1-COAX]
    style: mixed
  - text: "Hole #1 and hole #4, diameters."
    required: [H1-DIA, H4-DIA]
    style: reference
  - text: "Does the groove below the counterbores run parallel? And is the seat of counterbore two deep enough?"
    required: [G1-PAR, CB2-SEAT]
    style: multi
  - text: "Check the depth of the relief groove on the base."
    refuse: true
    style: refusal
    why: "relief groove R1 has no requirement"
  - text: "Measure the two small cable holes above the counterbores."
    refuse: true
    style: refusal
    why: "cable holes K1/K2 have no requirements"
  - text: "Is the back of the upright flat, where the cable holes come out?"
    refuse: true
    style: refusal
    why: "upright_back has no requirements"
  - text: "Check the concentricity of the second counterbore."
    refuse: true
    style: refusal
    why: "coaxiality is only required on CB1"
  - text: "Check the base top for dents around the relief groove."
    refuse: true
    style: refusal
    why: "no defect-depth requirement on base_top"
  - text: "How thick is the base flange? Measure it."
    refuse: true
    style: refusal
    why: "no thickness requirement"
  - text: "Measure the mounting hole diameters and the hardness of the bracket."
    refuse: true
    style: refusal
    why: "hardness is not covered by any requirement"
  - text: "Deburr the cable holes before it goes to assembly."
    refuse: true
    style: refusal
    why: "deburring is an operation, not an inspection"
  - text: "Width of the groove between the mounting holes on the base."
    refuse: true
    style: refusal
    why: "that is relief groove R1, which has no requirement"
  - text: "Is the bracket bent? Check the angle between the two legs."
    refuse: true
    style: refusal
    why: "no angle requirement between the flanges"
