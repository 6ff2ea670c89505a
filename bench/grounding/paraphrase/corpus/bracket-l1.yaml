workpiece: bracket-l1
instructions:
  - text: "Is hole 2 in the right place?"
    required: [H2-POS]
    style: reference
  - text: "Check the size of all four mounting holes in the base."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: synonym
  - text: "Is the base flange warped? Check the inner face where the bolts go through."
    required: [M-FLAT]
    style: synonym
  - text: "Is the inside face of the upright flat?"
    required: [U-FLAT]
    style: geometry
  - text: "Any scratches or dents on the inner face of the upright deeper than allowed?"
    required: [U-DENT]
    style: synonym
  - text: "Distance from H1 to H2, centre to centre."
    required: [H-SPACING]
    style: synonym
  - text: "Will it bolt down OK?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Can we put this bracket into the assembly, or does it need to go back?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: function
  - text: "Full inspection, everything on the drawing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, U-FLAT, U-DENT]
    style: whole
  - text: "Check both counterbored seats on the upright: outer diameter, through-bore and seat depth."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB2-OD, CB2-ID, CB2-SEAT]
    style: multi
  - text: "Are the two seat depths matching each other?"
    required: [CB-CONS]
    style: synonym
  - text: "groove under the counterbores: length, width, depth"
    required: [G1-LEN, G1-WID, G1-DEPTH]
    style: terse
  - text: "Is the shallow groove on the upright parallel like it should be?"
    required: [G1-PAR]
    style: synonym
  - text: "⌀ H3"
    required: [H3-DIA]
    style: gdt
  - text: "⌖ on all four base holes, ref A|B|C"
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: gdt
  - text: "◎ CB1"
    required: [CB1-COAX]
    style: gdt
  - text: "The fourth mounting hole - is it drilled to the right size?"
    required: [H4-DIA]
    style: ordinal
  - text: "Check the first counterbore's position and its coaxiality."
    required: [CB1-POS, CB1-COAX]
    style: ordinal
  - text: "Is the second counterbore on the upright where it belongs?"
    required: [CB2-POS]
    style: ordinal
  - text: "Check the flatness of the base top and the depth of the groove on the upright."
    required: [M-FLAT, G1-DEPTH]
    style: multi
  - text: "check flatnes of the upright face and the groove widht"
    required: [U-FLAT, G1-WID]
    style: typo
  - text: "diamter of hole 1 only pls"
    required: [H1-DIA]
    style: typo
  - text: "Could you kindly confirm the seat depth of counterbore 2? Many thanks."
    required: [CB2-SEAT]
    style: polite
  - text: "The base hole diagonally opposite H1 - is it on position?"
    required: [H3-POS]
    style: geometry
  - text: "The hole next to H1 along the long edge, 34 mm over - check its diameter."
    required: [H2-DIA]
    style: geometry
  - text: "Check everything that's called out on the inner face of the upright."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, U-FLAT, U-DENT]
    style: geometry
  - text: "Everything on the base top, please, the face with the four mounting holes."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT]
    style: geometry
  - text: "CB2 counterbore OD and ID"
    required: [CB2-OD, CB2-ID]
    style: terse
  - text: "Is the bore in counterbore 1 concentric with its counterbore?"
    required: [CB1-COAX]
    style: synonym
  - text: "Are the mounting holes in the base on position and is the 34 mm spacing held?"
    required: [H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING]
    style: multi
  - text: "Will the cap screw head fit in counterbore 1? Just the big diameter."
    required: [CB1-OD]
    style: function
  - text: "Are the base holes big enough for the M6 clearance? Diameters only."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: function
  - text: "Base holes - any of them drilled off-spot?"
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: slang
  - text: "Upright inner face: flatness and dent depth, nothing else."
    required: [U-FLAT, U-DENT]
    style: terse
  - text: "Please check hole #4 position and hole #3 size."
    required: [H4-POS, H3-DIA]
    style: reference
  - text: "seat depth on both cb's + consistency"
    required: [CB1-SEAT, CB2-SEAT, CB-CONS]
    style: terse
  - text: "Customer incoming inspection: we need the groove checked against the drawing, all of it."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: mixed
  - text: "The groove below the two counterbored seats, is it cut too deep?"
    required: [G1-DEPTH]
    style: geometry
  - text: "Hi, MES here - the line wants CB1 signed off on its own: both diameters, seat, coaxiality and position."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS]
    style: mixed
  - text: "Hole H2 - size and location, thanks."
    required: [H2-DIA, H2-POS]
    style: reference
  - text: "Check the flatness of the underside of the base."
    refuse: true
    style: refusal
    why: "base_bottom has no requirements"
  - text: "Is counterbore 2 coaxial with its bore?"
    refuse: true
    style: refusal
    why: "coaxiality is only required on CB1"
  - text: "Check for dents on the base top around the mounting holes."
    refuse: true
    style: refusal
    why: "no defect-depth requirement on base_top"
  - text: "Is the angle between the base and the upright 90 degrees?"
    refuse: true
    style: refusal
    why: "no angle or perpendicularity requirement between the flanges"
  - text: "Check the threads in the four mounting holes."
    refuse: true
    style: refusal
    why: "the holes are plain; no thread requirement on the sheet"
  - text: "Check hole 5 on the base."
    refuse: true
    style: refusal
    why: "the base has only four holes"
  - text: "Measure the powder coat thickness on the bracket."
    refuse: true
    style: refusal
    why: "no coating requirement"
  - text: "Check the flatness of the base top and its surface roughness."
    refuse: true
    style: refusal
    why: "surface roughness is not covered by any requirement"
  - text: "How deep are the mounting holes?"
    refuse: true
    style: refusal
    why: "no depth requirement on H1-H4"
  - text: "Is the back of the upright flat?"
    refuse: true
    style: refusal
    why: "upright_back has no requirements"
