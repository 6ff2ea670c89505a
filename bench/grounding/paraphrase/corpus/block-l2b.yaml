workpiece: block-l2b
instructions:
  - text: "Is hole 3 on the mounting face where it should be?"
    required: [H3-POS]
    style: reference
  - text: "Measure the diameter of H2 only. Nothing else on this one."
    required: [H2-DIA]
    style: terse
  - text: "How flat is the mounting face? The one with the four bolt holes around the bigger pilot hole."
    required: [A-FLAT]
    style: geometry
  - text: "Has the sealing face warped at all after machining?"
    required: [B-FLAT]
    style: synonym
  - text: "Any dings or nicks on the sealing face deeper than the drawing allows?"
    required: [B-DENT]
    style: synonym
  - text: "groove on the seal face - width and depth pls"
    required: [G1-WID, G1-DEPTH]
    style: terse
  - text: "How long is the straight groove that runs across the upper half of the sealing face?"
    required: [G1-LEN]
    style: geometry
  - text: "Does the seal groove run parallel the way it's drawn, or is it skewed?"
    required: [G1-PAR]
    style: synonym
  - text: "Check the centre-to-centre distance between bolt holes 1 and 2."
    required: [S-H12]
    style: synonym
  - text: "pitch H2 to H3"
    required: [S-H23]
    style: terse
  - text: "Are all four bolt holes on the mounting face the right size?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: synonym
  - text: "Are the four bolt holes located correctly? Position only, I don't need sizes."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: synonym
  - text: "Will this block seal? We had a leaker on the last batch and I want this one checked for it."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: function
  - text: "Can the fitters bolt this up and assemble it, or is something going to stop them?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Full inspection please, every requirement on the drawing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: whole
  - text: "Is this part good to ship to the customer?"
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Check the seat depth on both counterbores and make sure the two seats match each other."
    required: [CB1-SEAT, CB2-SEAT, CB-CONS]
    style: multi
  - text: "Outer diameter of counterbore 1."
    required: [CB1-OD]
    style: reference
  - text: "Is the through-hole in CB2 the right size? The small bore, not the counterbore itself."
    required: [CB2-ID]
    style: synonym
  - text: "◎ on CB1 please"
    required: [CB1-COAX]
    style: gdt
  - text: "On the first counterbore, is the small bore concentric with the big one?"
    required: [CB1-COAX]
    style: ordinal
  - text: "⌖ CB1 and CB2"
    required: [CB1-POS, CB2-POS]
    style: gdt
  - text: "Check the flatnes of face A and the diamter of hole 4"
    required: [A-FLAT, H4-DIA]
    style: typo
  - text: "Could you please measure how deep the groove on the sealing face is? Thank you very much."
    required: [G1-DEPTH]
    style: polite
  - text: "Third bolt hole: size and position."
    required: [H3-DIA, H3-POS]
    style: ordinal
  - text: "The second counterbore on the clamping face - check the big diameter and the seat depth."
    required: [CB2-OD, CB2-SEAT]
    style: ordinal
  - text: "The bolt hole diagonally across from H1 on the mounting face, is it drilled in the right spot?"
    required: [H3-POS]
    style: geometry
  - text: "Is the counterbore diagonally opposite CB1 sitting where the drawing puts it?"
    required: [CB2-POS]
    style: geometry
  - text: "Everything that's called out on the sealing face, please."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: geometry
  - text: "All the counterbore checks on the clamping face. Both of them."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: terse
  - text: "Is the groove cut to size - length, width and depth?"
    required: [G1-LEN, G1-WID, G1-DEPTH]
    style: multi
  - text: "Check the hole spacings on the bolt pattern."
    required: [S-H12, S-H23]
    style: synonym
  - text: "counterbor ID on #1 and the OD too"
    required: [CB1-ID, CB1-OD]
    style: typo
  - text: "Chek the grove widht on the sealing face"
    required: [G1-WID]
    style: typo
  - text: "Incoming goods here. Before we release the lot we only need the bolt hole positions and the flatness of the mounting face confirmed."
    required: [H1-POS, H2-POS, H3-POS, H4-POS, A-FLAT]
    style: mixed
  - text: "Bolt hole 1 - is it drilled oversize?"
    required: [H1-DIA]
    style: slang
  - text: "Is the sealing face dead flat and free of dents?"
    required: [B-FLAT, B-DENT]
    style: multi
  - text: "⏥ face A, ∥ on the groove G1"
    required: [A-FLAT, G1-PAR]
    style: gdt
  - text: "Check true position of the four bolt holes and the pitch between them as drawn."
    required: [H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23]
    style: multi
  - text: "Do the two counterbored holes on the clamp face have the right bores? Inner and outer diameter on each."
    required: [CB1-OD, CB1-ID, CB2-OD, CB2-ID]
    style: synonym
  - text: "Is the seat in counterbore 2 cut to the right depth?"
    required: [CB2-SEAT]
    style: reference
  - text: "Are the two counterbore seats consistent with each other?"
    required: [CB-CONS]
    style: synonym
  - text: "Is the seal track on the B face chewed up anywhere?"
    required: [B-DENT]
    style: slang
  - text: "H4: ⌀ and ⌖ to A-P/A-B/A-C."
    required: [H4-DIA, H4-POS]
    style: gdt
  - text: "Measure the diameter of the pilot hole in the middle of the mounting face."
    refuse: true
    style: refusal
    why: "the central pilot hole P1 has no requirement"
  - text: "Check the flatness of the face with the four small marker holes in a square."
    refuse: true
    style: refusal
    why: "face_E (marker holes) has no requirements; it only looks like the mounting face"
  - text: "Is counterbore 2 coaxial?"
    refuse: true
    style: refusal
    why: "coaxiality is only required on CB1, not CB2"
  - text: "How deep are the four bolt holes?"
    refuse: true
    style: refusal
    why: "no depth requirement on H1-H4"
  - text: "Check the flatness of the clamping face with the two counterbores."
    refuse: true
    style: refusal
    why: "face_C has no flatness requirement"
  - text: "Measure the surface roughness of the sealing face."
    refuse: true
    style: refusal
    why: "no surface finish requirement"
  - text: "Check the flatness of face A and the thread in the pilot hole."
    refuse: true
    style: refusal
    why: "there are no threads on the sheet (and the pilot hole has no requirement)"
  - text: "Deburr the groove edges on face B."
    refuse: true
    style: refusal
    why: "deburring is an operation, not an inspection"
  - text: "Check the short slot in the middle of face D, length and width."
    refuse: true
    style: refusal
    why: "marker slot M1 on face_D has no requirements"
  - text: "Check the size of the four bolt holes and weigh the block."
    refuse: true
    style: refusal
    why: "weight is not covered by any requirement"
  - text: "Inspect hole 5 on the mounting face."
    refuse: true
    style: refusal
    why: "there is no H5; the fifth hole on face_A is the pilot hole, which has no requirement"
  - text: "What diameter are the two plain holes on the diagonal?"
    refuse: true
    style: refusal
    why: "plain holes M6/M7 on face_F have no requirements (look-alike of the counterbored face)"
  - text: "How many holes are there on the block in total?"
    refuse: true
    style: refusal
    why: "counting features is not an inspection requirement"
