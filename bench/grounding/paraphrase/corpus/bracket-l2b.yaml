workpiece: bracket-l2b
instructions:
  - text: "Check the diameter of hole 3."
    required: [H3-DIA]
    style: reference
  - text: "Is H2 in the right place?"
    required: [H2-POS]
    style: reference
  - text: "Measure the bore size of #4 on the base."
    required: [H4-DIA]
    style: reference
  - text: "Check where the second mounting hole on the base sits, position only."
    required: [H2-POS]
    style: ordinal
  - text: "How big is the first hole in the base?"
    required: [H1-DIA]
    style: ordinal
  - text: "Is the base warped? I mean the inside face of the base flange with the four mounting holes."
    required: [M-FLAT]
    style: synonym
  - text: "Check the upright for bow, the inner face with the two counterbores on it."
    required: [U-FLAT]
    style: synonym
  - text: "Any dents or dings on the front of the upright between the gussets? Check how deep they go."
    required: [U-DENT]
    style: synonym
  - text: "Centre-to-centre distance between hole 1 and hole 2 please."
    required: [H-SPACING]
    style: synonym
  - text: "Are H1 and H2 24 apart like the print says?"
    required: [H-SPACING]
    style: reference
  - text: "How deep is the groove under the counterbores on the upright?"
    required: [G1-DEPTH]
    style: geometry
  - text: "Measure the width and the length of the slot on the upright face."
    required: [G1-WID, G1-LEN]
    style: multi
  - text: "Make sure the groove on the upright runs parallel like it should."
    required: [G1-PAR]
    style: synonym
  - text: "Seat depth CB1."
    required: [CB1-SEAT]
    style: terse
  - text: "On both counterbores in the upright, check the big diameter and the small diameter."
    required: [CB1-OD, CB1-ID, CB2-OD, CB2-ID]
    style: multi
  - text: "Is the through hole of CB2 to size?"
    required: [CB2-ID]
    style: synonym
  - text: "◎ 0.1 on CB1 - is the counterbore concentric with its hole?"
    required: [CB1-COAX]
    style: gdt
  - text: "⌖ 0.12 on all four base holes."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: gdt
  - text: "⏥ 0.04 on the top of the base."
    required: [M-FLAT]
    style: gdt
  - text: "Are the two counterbored seats cut to the same depth as each other?"
    required: [CB-CONS]
    style: synonym
  - text: "Are the counterbores on the upright in the right spots?"
    required: [CB1-POS, CB2-POS]
    style: synonym
  - text: "Will this bracket bolt down OK?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "We're about to fit this into the assembly. Is it ready for that?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: function
  - text: "Full inspection please, everything on the drawing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING, M-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, U-FLAT, U-DENT]
    style: whole
  - text: "Check flatnes of the base top and the diamter of hole 4."
    required: [M-FLAT, H4-DIA]
    style: typo
  - text: "counterbor seat depth on both counterbors in the upright"
    required: [CB1-SEAT, CB2-SEAT]
    style: typo
  - text: "Could you kindly verify the groove width on the upright face? Nothing else needed, thanks."
    required: [G1-WID]
    style: polite
  - text: "Only the diameter of hole 2, nothing more."
    required: [H2-DIA]
    style: terse
  - text: "Check the flatness of the face with the four holes and how deep the groove is."
    required: [M-FLAT, G1-DEPTH]
    style: multi
  - text: "Fitter says the cap screw in the first counterbore sits proud. Can you check how deep that seat is, and the counterbore diameter while you're at it?"
    required: [CB1-SEAT, CB1-OD]
    style: mixed
  - text: "Check positions and diameters of all the mounting holes in the base."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS]
    style: multi
  - text: "Holes 3 and 4: size only."
    required: [H3-DIA, H4-DIA]
    style: terse
  - text: "Incoming goods: verify the hole pattern in the base - true position of each of the four holes plus the 24 mm spacing between H1 and H2."
    required: [H1-POS, H2-POS, H3-POS, H4-POS, H-SPACING]
    style: mixed
  - text: "Give me every check there is on the groove in the upright."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: multi
  - text: "Upright front face: flatness and damage."
    required: [U-FLAT, U-DENT]
    style: terse
  - text: "Is CB2 located correctly, and is its seat depth OK?"
    required: [CB2-POS, CB2-SEAT]
    style: reference
  - text: "How long is the groove below the two counterbores?"
    required: [G1-LEN]
    style: geometry
  - text: "hole dia H1 H2"
    required: [H1-DIA, H2-DIA]
    style: terse
  - text: "I need the inside diameter of the second counterbore and the outside diameter of the first one. Just those two."
    required: [CB2-ID, CB1-OD]
    style: ordinal
  - text: "Hey, is the front of the upright dead flat or is it potato-chipped?"
    required: [U-FLAT]
    style: slang
  - text: "Check the surface roughness on the top of the base."
    refuse: true
    style: refusal
    why: no surface finish or roughness requirement on the sheet
  - text: "How deep are the four mounting holes in the base?"
    refuse: true
    style: refusal
    why: no depth requirement on H1-H4, only diameter and position
  - text: "Check the coaxiality of CB2."
    refuse: true
    style: refusal
    why: only CB1 has a coaxiality requirement
  - text: "Check the two pin seats on the underside of the base."
    refuse: true
    style: refusal
    why: the underside of the base has no features or requirements on this sheet
  - text: "Check the flatness of the base top and make sure the powder coat isn't chipped."
    refuse: true
    style: refusal
    why: coating condition is not covered by any requirement
  - text: "Measure the diameter of hole 5 on the base."
    refuse: true
    style: refusal
    why: the base has only four holes, there is no hole 5
  - text: "Look for dents and dings on the top face of the base."
    refuse: true
    style: refusal
    why: defect depth is only required on the upright front, not on the base
  - text: "Please deburr the counterbores on the upright before it goes out."
    refuse: true
    style: refusal
    why: deburring is an operation, not an inspection
  - text: "What does this bracket weigh?"
    refuse: true
    style: refusal
    why: no weight requirement
  - text: "Check the gussets for cracks."
    refuse: true
    style: refusal
    why: the gusset ends carry no requirements and cracks are not covered
