workpiece: cylinder-l2a
instructions:
  - text: "Size check on through hole #1, mounting side."
    required: [H1-DIA]
    style: reference
  - text: "Need TP on H2 to A/B/C."
    required: [H2-POS]
    style: gdt
  - text: "Is the third through hole located right?"
    required: [H3-POS]
    style: ordinal
  - text: "Is the hole across from #2 the right size?"
    required: [H4-DIA]
    style: geometry
  - text: "distance H1 to H3 centre-to-centre"
    required: [BC-SPACING]
    style: terse
  - text: "Is the disc warped on the side with the drive slot?"
    required: [A-FLAT]
    style: geometry
  - text: "mounting face bowed?"
    required: [A-FLAT]
    style: slang
  - text: "Flatness of the face where the bolt holes come out, please."
    required: [B-FLAT]
    style: geometry
  - text: "Does the sealing side have any nicks or dings deep enough to matter?"
    required: [B-DENT]
    style: synonym
  - text: "Radial seal groove - how wide is it?"
    required: [G1-WID]
    style: synonym
  - text: "Length of the seal groove on the sealing end, should come out at 10."
    required: [G1-LEN]
    style: synonym
  - text: "Groove depth and parallelism, sealing side."
    required: [G1-DEPTH, G1-PAR]
    style: multi
  - text: "grove width on end B"
    required: [G1-WID]
    style: typo
  - text: "Pilot counterbore OD and ID on the mounting end."
    required: [CB1-OD, CB1-ID]
    style: multi
  - text: "Step depth in the pilot counterbore where the shoulder sits - end A."
    required: [CB1-SEAT]
    style: synonym
  - text: "Runout of the centre counterbore on the mounting face against the datums - is it on axis?"
    required: [CB1-COAX]
    style: synonym
  - text: "coaxality of CB1"
    required: [CB1-COAX]
    style: typo
  - text: "Seal-side counterbore: give me all three numbers, outer ⌀, inner ⌀ and seat depth."
    required: [CB2-OD, CB2-ID, CB2-SEAT]
    style: multi
  - text: "Sealing end counterbore outer diameter only."
    required: [CB2-OD]
    style: terse
  - text: "Seat depth of the counterbore on the end opposite the drive slot."
    required: [CB2-SEAT]
    style: geometry
  - text: "Quick one: the inner bore of the seal-side counterbore, the ⌀8."
    required: [CB2-ID]
    style: synonym
  - text: "Do the two centre bores match each other?"
    required: [BORE-CONS]
    style: synonym
  - text: "Is it going to bolt up to the housing without a fight?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT]
    style: function
  - text: "Will the seal side hold pressure?"
    required: [CB1-ID, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: function
  - text: "Leak test failed on the rig. Before we scrap it, go through everything that affects sealing."
    required: [CB1-ID, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: mixed
  - text: "Everything on the print, please - the customer wants a full report."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: whole
  - text: "Is this one fit to send out to the customer?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT, CB2-OD, CB2-ID, CB2-SEAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, BORE-CONS]
    style: function
  - text: "Hello, could you measure the diameters of holes 1 through 4 and nothing else? Many thanks."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: polite
  - text: "true postion H1 H2 H3 H4"
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: typo
  - text: "⏥ 0.04 on both ends of the disc."
    required: [A-FLAT, B-FLAT]
    style: gdt
  - text: "Just H4, location only."
    required: [H4-POS]
    style: terse
  - text: "Bolt holes: size, position, and the span across the circle from 1 to 3."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING]
    style: multi
  - text: "Groove on the face with the bolt-hole exits: full check of its length, width, depth and parallelism."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR]
    style: geometry
  - text: "Is the first hole in position, and is it the right diameter?"
    required: [H1-POS, H1-DIA]
    style: ordinal
  - text: "Check the central bore on the mounting side sits on the axis, and check the flatness of the sealing side."
    required: [CB1-COAX, B-FLAT]
    style: multi
  - text: "Damage check on the sealing face for scratches. While you're at it, the flatness of that same face."
    required: [B-DENT, B-FLAT]
    style: mixed
  - text: "We're assembling these tomorrow, can you do the ready-for-assembly check on the mounting end?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, BC-SPACING, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, A-FLAT]
    style: function
  - text: "How deep are the bolt holes on the mounting end?"
    refuse: true
    style: refusal
    why: the bolt holes are through holes with no depth requirement
  - text: "Measure the width of the drive slot."
    refuse: true
    style: refusal
    why: drive slot W1 has no requirements
  - text: "Check the diameter of bolt-hole exit E3 on the sealing side."
    refuse: true
    style: refusal
    why: the hole exits E1-E4 on end_B have no requirements
  - text: "Is the clocking hole positioned right?"
    refuse: true
    style: refusal
    why: clocking hole K1 has no requirements
  - text: "Check the hardness of the disc."
    refuse: true
    style: refusal
    why: no hardness requirement
  - text: "Measure the outside diameter of the disc rim."
    refuse: true
    style: refusal
    why: the rim (mantle) is not inspected and has no requirement
  - text: "Check the pilot counterbore seat depth and the surface finish on its floor."
    refuse: true
    style: refusal
    why: surface finish is not covered by any requirement
  - text: "Is the drive slot parallel?"
    refuse: true
    style: refusal
    why: parallelism is only required for seal groove G1, not drive slot W1
  - text: "Count the holes on the mounting end."
    refuse: true
    style: refusal
    why: counting is not an inspection requirement on the sheet
