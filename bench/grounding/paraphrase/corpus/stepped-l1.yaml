workpiece: stepped-l1
instructions:
  - text: "Is hole 2 on the top face in the right place?"
    required: [H2-POS]
    style: reference
  - text: "Only the diameter of H1 please, nothing else."
    required: [H1-DIA]
    style: reference
  - text: "Check the centre-to-centre distance between the two plain holes on the high tread. Should be 16."
    required: [H-SPACING]
    style: synonym
  - text: "How tall is the step on the top? Drawing says 5 mm."
    required: [S1-HEIGHT]
    style: synonym
  - text: "step height, top. go."
    required: [S1-HEIGHT]
    style: terse
  - text: "Is the plain end face flat? It's the one the gasket goes against."
    required: [C-FLAT]
    style: geometry
  - text: "Any dings or nicks on the sealing end? Customer bounced the last lot for damage there."
    required: [C-DENT]
    style: synonym
  - text: "Check for warpage on the side with the two guide grooves."
    required: [B-FLAT]
    style: geometry
  - text: "Will it seal?"
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, C-FLAT, C-DENT]
    style: function
  - text: "The fitters want to know if this block is ready to go on the assembly line."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS]
    style: function
  - text: "Good to ship? I need full conformance before it leaves the building."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT, C-FLAT, C-DENT]
    style: function
  - text: "Full inspection, everything on the drawing."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT, C-FLAT, C-DENT]
    style: whole
  - text: "cb1 seat depth, cb2 seat depth, and are they the same"
    required: [CB1-SEAT, CB2-SEAT, CB-CONS]
    style: terse
  - text: "Are both counterbore seats cut to the same depth?"
    required: [CB-CONS]
    style: synonym
  - text: "Is the first counterbore concentric? Big bore and small bore need to be on the same axis."
    required: [CB1-COAX]
    style: ordinal
  - text: "⌀10 counterbore on CB2 – in tolerance?"
    required: [CB2-OD]
    style: gdt
  - text: "Check the through-hole diameter under counterbore #1, the 6 mm one."
    required: [CB1-ID]
    style: reference
  - text: "How deep does the 6 mm bore in the first counterbore go? Should be 9 overall."
    required: [CB1-DEPTH]
    style: ordinal
  - text: "Check the flatnes of the sealing face and the depth of the first plain hole on top."
    required: [C-FLAT, H1-DEPTH]
    style: typo
  - text: "Measure the diamter of both plain holes on the top face."
    required: [H1-DIA, H2-DIA]
    style: typo
  - text: "counterbor positions, both of them, against A|B|C"
    required: [CB1-POS, CB2-POS]
    style: typo
  - text: "True position ⌖ on H1 and H2, plus the 16 mm spacing between them."
    required: [H1-POS, H2-POS, H-SPACING]
    style: gdt
  - text: "Groove 1: width, depth, length."
    required: [G1-WID, G1-DEPTH, G1-LEN]
    style: terse
  - text: "Is the second guide groove deep enough? It should be 2 mm."
    required: [G2-DEPTH]
    style: ordinal
  - text: "Are the two guide grooves the same width as each other?"
    required: [G-CONS]
    style: synonym
  - text: "Will a 4 mm key slide into both guide grooves? Just check the widths."
    required: [G1-WID, G2-WID]
    style: function
  - text: "Parallelism of groove G1 to datum D."
    required: [G1-PAR]
    style: gdt
  - text: "Could you please check everything on the face with the two guide grooves? Thanks a lot."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT]
    style: polite
  - text: "Everything on the stepped top face: the counterbores, the two holes and the step."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT]
    style: geometry
  - text: "Full check of both counterbores. Sizes, depths, positions, the lot."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: synonym
  - text: "The counterbore nearer the step edge, the one in line with hole 2: position only."
    required: [CB2-POS]
    style: geometry
  - text: "The plain hole sitting in line with the first counterbore, how deep is it?"
    required: [H1-DEPTH]
    style: geometry
  - text: "Hello, incoming goods here. We only need the sealing end checked, flatness and any surface damage. Nothing else please."
    required: [C-FLAT, C-DENT]
    style: polite
  - text: "Both flatness callouts please (long side face and end face)."
    required: [B-FLAT, C-FLAT]
    style: gdt
  - text: "Check how long the grooves on the side face are, both of them."
    required: [G1-LEN, G2-LEN]
    style: synonym
  - text: "Pilot hole size on CB2, and is its seat 3 mm deep?"
    required: [CB2-ID, CB2-SEAT]
    style: multi
  - text: "Shift lead here. Screw heads were sitting proud on the last batch. Check the seat depth on both counterbores and that the 10 mm bores are on size."
    required: [CB1-SEAT, CB2-SEAT, CB1-OD, CB2-OD]
    style: mixed
  - text: "Is groove 2 wide enough and long enough?"
    required: [G2-WID, G2-LEN]
    style: reference
  - text: "H1 looks off. check pos"
    required: [H1-POS]
    style: slang
  - text: "Is hole number 2 on the top face 6 mm across?"
    required: [H2-DIA]
    style: reference
  - text: "Check the surface finish on the sealing end, I think it's Ra 0.8."
    refuse: true
    style: refusal
    why: no surface roughness requirement on the sheet
  - text: "Is the top face flat?"
    refuse: true
    style: refusal
    why: face_A has no flatness requirement
  - text: "Check the threads in the four tapped holes on the bottom."
    refuse: true
    style: refusal
    why: no thread requirement; T1-T4 have no requirements at all
  - text: "How deep is hole 2 on the top face?"
    refuse: true
    style: refusal
    why: H2 has no depth requirement (only H1 depth is called out)
  - text: "Check concentricity of counterbore 2."
    refuse: true
    style: refusal
    why: only CB1 has a coaxiality requirement
  - text: "Measure the diameter of the three little marker holes in a row on the side."
    refuse: true
    style: refusal
    why: marker holes M1-M3 have no requirements
  - text: "Deburr the grooves on face B, then recheck them."
    refuse: true
    style: refusal
    why: deburring is a machining operation, not an inspection
  - text: "Check the flatness of the sealing face and weigh the part while you're at it."
    refuse: true
    style: refusal
    why: weight is not a requirement on the sheet
  - text: "Is groove 2 parallel to datum D?"
    refuse: true
    style: refusal
    why: only G1 has a parallelism requirement
  - text: "How many holes are there on the bottom face?"
    refuse: true
    style: refusal
    why: counting features is not an inspection requirement
  - text: "Check the depth of the 6 mm bore under counterbore 2."
    refuse: true
    style: refusal
    why: CB2 has no inner depth requirement
