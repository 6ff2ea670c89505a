workpiece: cylinder-l2b
instructions:
  - text: "Bolt hole 4 on the collar end - diameter."
    required: [H4-DIA]
    style: reference
  - text: "H3 size + TP"
    required: [H3-DIA, H3-POS]
    style: terse
  - text: "Is the fourth bolt hole where it belongs?"
    required: [H4-POS]
    style: ordinal
  - text: "Second hole on the bolt circle - is the bore size in tolerance?"
    required: [H2-DIA]
    style: ordinal
  - text: "Check the hole opposite H3 for diameter."
    required: [H1-DIA]
    style: geometry
  - text: "Check hole number 1 for location only."
    required: [H1-POS]
    style: reference
  - text: "Centre distance between hole 1 and hole 3, 32 nominal."
    required: [BC-SPACING]
    style: synonym
  - text: "Flatness of the end next to the wrench flats."
    required: [A-FLAT]
    style: geometry
  - text: "Is the end with the vent hole and the four screw seats flat?"
    required: [B-FLAT]
    style: geometry
  - text: "Any dents on the shank-end face?"
    required: [B-DENT]
    style: geometry
  - text: "O-ring groove on the sealing end: how deep?"
    required: [G1-DEPTH]
    style: synonym
  - text: "Seal groove length - it's the 8 mm slot on the sealing end."
    required: [G1-LEN]
    style: synonym
  - text: "Is the groove on the end with the screw seats wide enough?"
    required: [G1-WID]
    style: geometry
  - text: "Check the radial groove on end B is parallel per the drawing, ∥ 0.05 to D."
    required: [G1-PAR]
    style: gdt
  - text: "paralelism of the seal grove"
    required: [G1-PAR]
    style: typo
  - text: "Main counterbore on the mounting end - outside diameter."
    required: [CB1-OD]
    style: synonym
  - text: "Measure the inner diameter of the central counterbore on end A and of the one on end B."
    required: [CB1-ID, CB2-ID]
    style: multi
  - text: "Are the two central bores consistent with each other?"
    required: [BORE-CONS]
    style: synonym
  - text: "Is the pilot counterbore centred on the axis of the hub? Concentricity, I mean."
    required: [CB1-COAX]
    style: synonym
  - text: "seat depth, central counterbore, sealing end"
    required: [CB2-SEAT]
    style: terse
  - text: "CB2 outer dia"
    required: [CB2-OD]
    style: terse
  - text: "counterbore diamters in the middle of the collar end, both of them"
    required: [CB1-OD, CB1-ID]
    style: typo
  - text: "flatnes of both ends"
    required: [A-FLAT, B-FLAT]
    style: typo
  - text: "Can the fitters bolt this hub onto the gearbox?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT]
    style: function
  - text: "Is it leakproof?"
    required: [CB1-ID, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: function
  - text: "Do the full conformance inspection."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: whole
  - text: "Incoming goods: check everything that's called out on the drawing, all of it, before we accept the lot."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: whole
  - text: "Would you kindly check the flatness of the mounting end and the width of the seal groove? Thank you."
    required: [A-FLAT, G1-WID]
    style: polite
  - text: "Positions of all the bolt holes on the mounting end, that's it."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: reference
  - text: "The mounting-end counterbore: seat depth and coaxiality."
    required: [CB1-SEAT, CB1-COAX]
    style: multi
  - text: "Scratches or dings on the sealing end, plus the groove depth."
    required: [B-DENT, G1-DEPTH]
    style: multi
  - text: "Whole sealing-end centre counterbore please: ⌀13 outer, ⌀8 inner and the 2.5 seat."
    required: [CB2-OD, CB2-ID, CB2-SEAT]
    style: gdt
  - text: "Everything on the four bolt holes: diameters, positions and the spacing across."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING]
    style: multi
  - text: "Our last batch leaked at the groove. Measure the groove's length, width and depth and check the seal face for dents. Skip the bores this time."
    required: [G1-LEN, G1-WID, G1-DEPTH, B-DENT]
    style: mixed
  - text: "Does the mounting end pass, so assembly can put it together?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT]
    style: function
  - text: "Is the shank end twisted or out of flat? And check the ⌀8 pilot on the collar end for size."
    required: [B-FLAT, CB1-ID]
    style: mixed
  - text: "Check the counterbore sizes on the four screw seats."
    refuse: true
    style: refusal
    why: screw seats S1-S4 have no requirements
  - text: "Measure the vent hole diameter on the sealing end."
    refuse: true
    style: refusal
    why: vent hole V1 has no requirements
  - text: "Check the width across the wrench flats on the collar."
    refuse: true
    style: refusal
    why: the collar is not inspected and has no requirement
  - text: "How deep is the drive slot on the mounting end?"
    refuse: true
    style: refusal
    why: drive slot W1 has no requirements
  - text: "Check the flatness of the shank."
    refuse: true
    style: refusal
    why: the shank mantle is not inspected; flatness is only on the two ends
  - text: "Coaxiality of the sealing-end counterbore, please."
    refuse: true
    style: refusal
    why: coaxiality is only required for CB1, not CB2
  - text: "Check the thread in the screw seats."
    refuse: true
    style: refusal
    why: the sheet has no threads
  - text: "Measure the bolt hole diameters and then polish the sealing face."
    refuse: true
    style: refusal
    why: polishing is an operation, not an inspection
  - text: "What colour is the anodising on the hub?"
    refuse: true
    style: refusal
    why: colour or coating is not covered by any requirement
  - text: "How deep are the bolt holes on the collar end?"
    refuse: true
    style: refusal
    why: no depth requirement on H1-H4
