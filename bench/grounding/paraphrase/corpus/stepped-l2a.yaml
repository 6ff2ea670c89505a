workpiece: stepped-l2a
instructions:
  - text: "Hole #1 on the top, is it positioned correctly?"
    required: [H1-POS]
    style: reference
  - text: "Just the bore size of H2. Don't touch anything else."
    required: [H2-DIA]
    style: reference
  - text: "Pitch between the two plain holes on the high tread, nominal 15."
    required: [H-SPACING]
    style: synonym
  - text: "Riser height, is it 8?"
    required: [S1-HEIGHT]
    style: terse
  - text: "The end with the little drain hole in the corner: is it flat?"
    required: [C-FLAT]
    style: geometry
  - text: "Any scratches or knocks on the drain-hole end deeper than the drawing allows?"
    required: [C-DENT]
    style: synonym
  - text: "Is the long side with the TWO grooves bowed at all? Not the side with the single shallow one."
    required: [B-FLAT]
    style: geometry
  - text: "The leak test rig is booked all week. Can you tell me first whether it will seal?"
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, C-FLAT, C-DENT]
    style: function
  - text: "Can we assemble it?"
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS]
    style: function
  - text: "Customer audit tomorrow. Full conformance inspection against the drawing please."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT, C-FLAT, C-DENT]
    style: whole
  - text: "Run the whole drawing on it."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT, C-FLAT, C-DENT]
    style: whole
  - text: "CB1 and CB2 seat depths match?"
    required: [CB-CONS]
    style: terse
  - text: "What's the big 10 mm diameter on the first counterbore measuring?"
    required: [CB1-OD]
    style: ordinal
  - text: "Counterbore 2: check the ⌀6 clearance hole and the ⌀10 counterbore."
    required: [CB2-ID, CB2-OD]
    style: multi
  - text: "Coaxiality ◎ of CB1 to A|B|C."
    required: [CB1-COAX]
    style: gdt
  - text: "Full depth of the small bore in counterbore one, 9 mm nominal."
    required: [CB1-DEPTH]
    style: synonym
  - text: "Check the diamter and the depth of hole 1 on the top face."
    required: [H1-DIA, H1-DEPTH]
    style: typo
  - text: "positon of both counterbores on the top pls"
    required: [CB1-POS, CB2-POS]
    style: typo
  - text: "Is the groov width the same on the two grooves of the two-groove side?"
    required: [G-CONS]
    style: typo
  - text: "Depth of the second groove on the side that has two of them."
    required: [G2-DEPTH]
    style: ordinal
  - text: "G1: length and parallelism."
    required: [G1-LEN, G1-PAR]
    style: reference
  - text: "Is the first guide groove running true, parallel to its datum?"
    required: [G1-PAR]
    style: ordinal
  - text: "Guide grooves, full check, both of them."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS]
    style: synonym
  - text: "Please inspect all the callouts on the face carrying the pair of guide grooves, including the flatness of that face. Thank you."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT]
    style: polite
  - text: "Do every requirement on the stepped top: counterbores, holes, riser."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT]
    style: whole
  - text: "Both counterbores on the top face, everything the drawing asks for on them."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: synonym
  - text: "The plain hole in line with counterbore 2, where is it and how big is it?"
    required: [H2-POS, H2-DIA]
    style: geometry
  - text: "The counterbore furthest from the riser: seat depth."
    required: [CB1-SEAT]
    style: geometry
  - text: "Good morning, could you check the flatness of the sealing end and also the step height? Many thanks."
    required: [C-FLAT, S1-HEIGHT]
    style: polite
  - text: "Check the seal face for dents and the seat depth of CB2."
    required: [C-DENT, CB2-SEAT]
    style: multi
  - text: "Widths of both grooves on face B."
    required: [G1-WID, G2-WID]
    style: synonym
  - text: "Planarity of face B and face C."
    required: [B-FLAT, C-FLAT]
    style: synonym
  - text: "WO 4471 op 30: top face bore diameters only (H1, H2 and the 6 mm bores of CB1 and CB2)."
    required: [H1-DIA, H2-DIA, CB1-ID, CB2-ID]
    style: mixed
  - text: "second groove length?"
    required: [G2-LEN]
    style: terse
  - text: "Are the two plain holes on top 15 apart, and are both of them in position?"
    required: [H-SPACING, H1-POS, H2-POS]
    style: multi
  - text: "Our screws bottomed out during assembly. Check how deep both counterbore seats are and how far the bore in the first counterbore goes down."
    required: [CB1-SEAT, CB2-SEAT, CB1-DEPTH]
    style: mixed
  - text: "How deep is the shallow groove on the long side, the side with only one groove?"
    refuse: true
    style: refusal
    why: groove G3 on face_D has no requirements
  - text: "Check the drain hole diameter on the sealing end."
    refuse: true
    style: refusal
    why: drain hole M1 has no requirements
  - text: "Check the seat depth of the counterbores on the bottom face."
    refuse: true
    style: refusal
    why: bottom counterbores F1/F2 have no requirements
  - text: "Is face D flat?"
    refuse: true
    style: refusal
    why: face_D has no flatness requirement
  - text: "Hardness test please, HRC, on the top face."
    refuse: true
    style: refusal
    why: no hardness requirement on the sheet
  - text: "Check the step height and the anodise colour."
    refuse: true
    style: refusal
    why: colour/coating is not a requirement on the sheet
  - text: "How deep is H2?"
    refuse: true
    style: refusal
    why: H2 has no depth requirement
  - text: "Is the bottom face flat? The one with the two counterbores."
    refuse: true
    style: refusal
    why: face_F has no flatness requirement
  - text: "Check the thread in CB1."
    refuse: true
    style: refusal
    why: the sheet has no threads or thread requirements
