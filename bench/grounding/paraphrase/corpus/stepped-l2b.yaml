workpiece: stepped-l2b
instructions:
  - text: "H2 location check."
    required: [H2-POS]
    style: terse
  - text: "Hole number 1 on the top, diameter only please."
    required: [H1-DIA]
    style: reference
  - text: "Distance between the centres of H1 and H2, should be 13 mm."
    required: [H-SPACING]
    style: synonym
  - text: "How high is the riser step? Not the rebate, the 6 mm one."
    required: [S1-HEIGHT]
    style: synonym
  - text: "End face under the rebate, the one with the drain hole: check that it's flat."
    required: [C-FLAT]
    style: geometry
  - text: "Look for damage on the sealing end. Dents, dings, anything deeper than allowed."
    required: [C-DENT]
    style: synonym
  - text: "Is the side with the two guide grooves twisted or warped?"
    required: [B-FLAT]
    style: geometry
  - text: "Will this block seal against the mating manifold?"
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, C-FLAT, C-DENT]
    style: function
  - text: "Is it ready for assembly?"
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS]
    style: function
  - text: "Everything. Every callout, full report."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT, C-FLAT, C-DENT]
    style: whole
  - text: "First article: complete dimensional inspection to the drawing, nothing skipped."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT, C-FLAT, C-DENT]
    style: whole
  - text: "Seat depth consistency between the two counterbores on top."
    required: [CB-CONS]
    style: synonym
  - text: "Check the second counterbore's big diameter."
    required: [CB2-OD]
    style: ordinal
  - text: "CB1: is the counterbore concentric with its through hole?"
    required: [CB1-COAX]
    style: synonym
  - text: "how deep's the thru bore on CB1, 9 nominal"
    required: [CB1-DEPTH]
    style: slang
  - text: "Inner diameter of both counterbores on the high tread."
    required: [CB1-ID, CB2-ID]
    style: synonym
  - text: "Check the flatnes of the grooved side and the width of groove 1."
    required: [B-FLAT, G1-WID]
    style: typo
  - text: "counterbor seat depth on CB1"
    required: [CB1-SEAT]
    style: typo
  - text: "Check the diamter and the position of hole 2 on top."
    required: [H2-DIA, H2-POS]
    style: typo
  - text: "Night shift left a note that the first guide groove looked shallow. Measure how deep it is."
    required: [G1-DEPTH]
    style: ordinal
  - text: "Groove 2, how long and how wide?"
    required: [G2-LEN, G2-WID]
    style: reference
  - text: "Is G1 within the ∥ 0.05 callout?"
    required: [G1-PAR]
    style: gdt
  - text: "Widths of the two guide grooves equal within 0.05?"
    required: [G-CONS]
    style: synonym
  - text: "Please check all of the guide groove dimensions, thank you."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS]
    style: polite
  - text: "Would you kindly inspect everything on the sealing face?"
    required: [C-FLAT, C-DENT]
    style: polite
  - text: "All requirements on the top face, the one with the riser and the rebate."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS, H1-DIA, H1-DEPTH, H1-POS, H2-DIA, H2-POS, H-SPACING, S1-HEIGHT]
    style: geometry
  - text: "Everything on face B."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, G2-LEN, G2-WID, G2-DEPTH, G-CONS, B-FLAT]
    style: reference
  - text: "Counterbores on the high tread, check the lot."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-DEPTH, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: terse
  - text: "The plain hole in line with the first counterbore: depth and position."
    required: [H1-DEPTH, H1-POS]
    style: geometry
  - text: "Counterbore closest to the riser edge, is it in position?"
    required: [CB2-POS]
    style: geometry
  - text: "⌖ true position for all four holes on top: CB1, CB2, H1, H2."
    required: [CB1-POS, CB2-POS, H1-POS, H2-POS]
    style: gdt
  - text: "Check the step height of the riser and both flatness callouts."
    required: [S1-HEIGHT, B-FLAT, C-FLAT]
    style: multi
  - text: "Fitter says the cap screws won't drop through the top counterbores. Check the clearance hole sizes and where the counterbores actually are."
    required: [CB1-ID, CB2-ID, CB1-POS, CB2-POS]
    style: mixed
  - text: "grooves deep enough? both"
    required: [G1-DEPTH, G2-DEPTH]
    style: slang
  - text: "MES job 22-118 / op 40: measure counterbore ODs, top face, CB1 + CB2."
    required: [CB1-OD, CB2-OD]
    style: mixed
  - text: "Check the height of the rebate step at the back of the top face."
    refuse: true
    style: refusal
    why: rebate step S2 has no requirements
  - text: "Measure the relief step on the bottom face."
    refuse: true
    style: refusal
    why: relief step S3 on face_F has no requirements
  - text: "Diameter of the two marker holes on the low back face."
    refuse: true
    style: refusal
    why: marker holes M2/M3 on face_D have no requirements
  - text: "Flatness of the high tread on top, please."
    refuse: true
    style: refusal
    why: face_A has no flatness requirement
  - text: "What does it weigh?"
    refuse: true
    style: refusal
    why: weight is not a requirement on the sheet
  - text: "Check C face flatness and its surface roughness."
    refuse: true
    style: refusal
    why: no surface roughness requirement on the sheet
  - text: "Is counterbore 2 concentric with its through hole?"
    refuse: true
    style: refusal
    why: only CB1 has a coaxiality requirement
  - text: "Position of the drain hole in the corner of the sealing end."
    refuse: true
    style: refusal
    why: drain hole M1 has no requirements
  - text: "Check the parallelism of both guide grooves."
    refuse: true
    style: refusal
    why: only G1 has a parallelism requirement; G2 has none
