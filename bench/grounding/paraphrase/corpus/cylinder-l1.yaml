workpiece: cylinder-l1
instructions:
  - text: "Is hole 3 sitting where it should on the mounting end?"
    required: [H3-POS]
    style: reference
  - text: "Measure the diameter of H1 please."
    required: [H1-DIA]
    style: reference
  - text: "#4 size only."
    required: [H4-DIA]
    style: terse
  - text: "Check the fourth hole on the bolt circle for position."
    required: [H4-POS]
    style: ordinal
  - text: "Is the third hole the right diameter?"
    required: [H3-DIA]
    style: ordinal
  - text: "How far apart are bolt holes 1 and 3, centre to centre? Should be 32."
    required: [BC-SPACING]
    style: synonym
  - text: "Is the hole opposite hole 2 in position?"
    required: [H4-POS]
    style: geometry
  - text: "Is the mounting end warped?"
    required: [A-FLAT]
    style: synonym
  - text: "Check the end with the bolt circle for flatness."
    required: [A-FLAT]
    style: geometry
  - text: "Is the sealing end face bowed at all?"
    required: [B-FLAT]
    style: synonym
  - text: "chek the flatnes of end B"
    required: [B-FLAT]
    style: typo
  - text: "Look for dents, dings or nicks on the sealing end and tell me how deep the worst one is."
    required: [B-DENT]
    style: synonym
  - text: "Is the sealing end all banged up?"
    required: [B-DENT]
    style: slang
  - text: "Seal groove: width, depth and length please."
    required: [G1-WID, G1-DEPTH, G1-LEN]
    style: multi
  - text: "How deep is the O-ring groove?"
    required: [G1-DEPTH]
    style: synonym
  - text: "Does the straight groove on the sealing end run parallel like the drawing wants?"
    required: [G1-PAR]
    style: synonym
  - text: "∥ check on G1 to datum D, 0.05 max."
    required: [G1-PAR]
    style: gdt
  - text: "Pilot counterbore on the mounting end: measure the big diameter of the step."
    required: [CB1-OD]
    style: synonym
  - text: "What's the bore size of the small inner diameter in the counterbore on end A?"
    required: [CB1-ID]
    style: synonym
  - text: "How deep is the seat in the counterbore on the end with the four bolt holes?"
    required: [CB1-SEAT]
    style: geometry
  - text: "Is the central counterbore on the bolt-circle end concentric with the part?"
    required: [CB1-COAX]
    style: synonym
  - text: "◎ CB1 ≤ 0.1 A|B|C"
    required: [CB1-COAX]
    style: gdt
  - text: "Sealing-end counterbore, outer diameter and seat depth. Nothing else on that one."
    required: [CB2-OD, CB2-SEAT]
    style: multi
  - text: "Inner diameter of the counterbore on the face opposite the bolt holes."
    required: [CB2-ID]
    style: geometry
  - text: "Are both centre bores the same size, end to end?"
    required: [BORE-CONS]
    style: synonym
  - text: "Will it bolt on to the mating part?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT]
    style: function
  - text: "Fitter here - does the mounting side check out so I can put it together?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT]
    style: function
  - text: "Will this leak once it's sealed up?"
    required: [CB1-ID, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: function
  - text: "Good to ship?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: function
  - text: "Full inspection, everything on the drawing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: whole
  - text: "Could you please check the flatness of the end with the bolt holes and also the depth of the seal groove? Thanks a lot."
    required: [A-FLAT, G1-DEPTH]
    style: polite
  - text: "Only the diameter of hole 2 please, don't touch anything else."
    required: [H2-DIA]
    style: reference
  - text: "diamter of all 4 bolt holes"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: typo
  - text: "counterbor seat depth on both ends"
    required: [CB1-SEAT, CB2-SEAT]
    style: typo
  - text: "Hole 1 - size and location."
    required: [H1-DIA, H1-POS]
    style: multi
  - text: "True position on all four bolt holes, ⌖ 0.12 to A|B|C."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: gdt
  - text: "Customer says the bolts won't line up. Check where each of the four holes sits and the distance across the circle between 1 and 3."
    required: [H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING]
    style: mixed
  - text: "We had a field return weeping at the groove end. Measure the groove completely - length, width, depth, parallelism - and the flatness of that face. Don't bother with the bores."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT]
    style: mixed
  - text: "Do the counterbore on the mounting end properly: both diameters, the seat depth, and whether it's on axis."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX]
    style: multi
  - text: "Sealing end only: the counterbore (OD, ID, seat), the groove (length, width, depth, parallel), face flatness and dents."
    required: [CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: multi
  - text: "Check the ⌀8 pilot bore on the bolt side matches the ⌀8 bore on the seal side within 0.05, and measure the ⌀13 step on the seal side."
    required: [BORE-CONS, CB2-OD]
    style: mixed
  - text: "Please check the surface roughness on the sealing face."
    refuse: true
    style: refusal
    why: no surface finish requirement on the sheet
  - text: "What's the diameter of the little clocking hole next to the bolt circle?"
    refuse: true
    style: refusal
    why: clocking hole K1 has no requirements
  - text: "How deep are the four bolt holes drilled?"
    refuse: true
    style: refusal
    why: no depth requirement on H1-H4
  - text: "Check the flatness of end B and make sure it's painted properly."
    refuse: true
    style: refusal
    why: paint is not covered by any requirement
  - text: "Is the seal groove in the right place on end B?"
    refuse: true
    style: refusal
    why: the groove has no position requirement
  - text: "Check the mounting end for dents and scratches."
    refuse: true
    style: refusal
    why: defect depth is only required on end_B, not end_A
  - text: "Measure concentricity of the counterbore on the sealing end."
    refuse: true
    style: refusal
    why: coaxiality is only required for CB1, not CB2
  - text: "Check the threads in the bolt holes."
    refuse: true
    style: refusal
    why: the sheet has no threads
  - text: "Position of hole 9?"
    refuse: true
    style: refusal
    why: the part has no hole 9
  - text: "Deburr the bore edges on end A and measure the bolt hole sizes."
    refuse: true
    style: refusal
    why: deburring is an operation, not an inspection
