workpiece: block-l1
instructions:
  - text: "Will it leak?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: function
  - text: "This block goes on the hydraulic manifold. Please confirm it will seal once it's bolted down."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: function
  - text: "Is this one ready to go to the assembly line?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Full conformance check, everything on the drawing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: whole
  - text: "First article - do the lot, every dimension and tolerance."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: whole
  - text: "How wide is the seal groove?"
    required: [G1-WID]
    style: synonym
  - text: "Groove on the sealing face: length and depth."
    required: [G1-LEN, G1-DEPTH]
    style: multi
  - text: "Is the O-ring groove running parallel like it should?"
    required: [G1-PAR]
    style: synonym
  - text: "Any dents or dings on the sealing face? How deep?"
    required: [B-DENT]
    style: synonym
  - text: "Operator saw a nick on the face with the groove after deburring - check how deep the damage goes."
    required: [B-DENT]
    style: mixed
  - text: "Is the sealing face bowed?"
    required: [B-FLAT]
    style: synonym
  - text: "Measure both diameters of CB1: the counterbore and the through hole underneath it."
    required: [CB1-OD, CB1-ID]
    style: multi
  - text: "How deep are the screw seats cut, and are the two of them the same depth?"
    required: [CB1-SEAT, CB2-SEAT, CB-CONS]
    style: multi
  - text: "Are the two counterbores cut evenly? Only the depth match between them, I don't need the absolute numbers."
    required: [CB-CONS]
    style: synonym
  - text: "Is CB1 concentric with its hole?"
    required: [CB1-COAX]
    style: synonym
  - text: "◎ 0.1 on CB1 wrt C-P|C-B|C-C"
    required: [CB1-COAX]
    style: gdt
  - text: "Position of both screw seats on the clamping face."
    required: [CB1-POS, CB2-POS]
    style: geometry
  - text: "Centre-to-centre from hole 1 to hole 2."
    required: [S-H12]
    style: synonym
  - text: "pitch H2 to H3"
    required: [S-H23]
    style: terse
  - text: "Is the mounting face flat?"
    required: [A-FLAT]
    style: synonym
  - text: "Only the diameter of hole 2."
    required: [H2-DIA]
    style: reference
  - text: "The fourth hole in the bolt pattern - where is it actually?"
    required: [H4-POS]
    style: ordinal
  - text: "Second counterbore, check the big diameter."
    required: [CB2-OD]
    style: ordinal
  - text: "seat depth CB2"
    required: [CB2-SEAT]
    style: terse
  - text: "CB1 ID"
    required: [CB1-ID]
    style: terse
  - text: "Everything on the face with the two counterbored holes."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: geometry
  - text: "Dimension the groove fully - width, length, depth and the parallelism."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: multi
  - text: "Will the cap screw heads sit properly in the seats? Check the counterbore diameter and how deep the counterbores are cut on both."
    required: [CB1-OD, CB2-OD, CB1-SEAT, CB2-SEAT]
    style: function
  - text: "counterbor depth on CB1"
    required: [CB1-SEAT]
    style: typo
  - text: "paralellism of the groove"
    required: [G1-PAR]
    style: typo
  - text: "flatnes of the mounting face and the sealing face"
    required: [A-FLAT, B-FLAT]
    style: typo
  - text: "Hi, could you please check the flatness of the face with the groove, and also see whether there are any dents on it? Many thanks."
    required: [B-FLAT, B-DENT]
    style: polite
  - text: "The face with four holes: are the holes in the right place and the right size, and is the hole-to-hole spacing on drawing?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23]
    style: geometry
  - text: "We use a 2 mm cord in that groove. Is the groove deep enough? Nothing else needed."
    required: [G1-DEPTH]
    style: function
  - text: "H1 and H3 diameters, nothing more."
    required: [H1-DIA, H3-DIA]
    style: reference
  - text: "Check the through-hole size under both counterbores."
    required: [CB1-ID, CB2-ID]
    style: synonym
  - text: "True pos on H1 thru H4, A-P|A-B|A-C."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: gdt
  - text: "Prep for leak test: groove and sealing face only, skip the bolt holes this time."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: mixed
  - text: "Both spacing dims on the bolt pattern, please."
    required: [S-H12, S-H23]
    style: polite
  - text: "Is CB2 coaxial with its clearance hole?"
    refuse: true
    style: refusal
    why: only CB1 has a coaxiality requirement; CB2 has none
  - text: "Check the spacing between hole 3 and hole 4."
    refuse: true
    style: refusal
    why: spacing is only required for H1-H2 and H2-H3, not H3-H4
  - text: "How deep are the four bolt holes on the mounting face?"
    refuse: true
    style: refusal
    why: H1-H4 have no depth requirement
  - text: "Check the flatness of the clamping face."
    refuse: true
    style: refusal
    why: face_C has no flatness requirement
  - text: "Look for dents on the mounting face."
    refuse: true
    style: refusal
    why: defect depth is only required on face_B, not on face_A
  - text: "Measure the diameters of the two marker holes on face E."
    refuse: true
    style: refusal
    why: marker holes M2 and M3 have no requirements
  - text: "Check the groove width and the Ra on the groove floor."
    refuse: true
    style: refusal
    why: no requirement covers surface roughness in the groove
  - text: "Weigh the block and log it."
    refuse: true
    style: refusal
    why: no requirement covers weight
