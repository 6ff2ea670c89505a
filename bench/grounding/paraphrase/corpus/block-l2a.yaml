workpiece: block-l2a
instructions:
  - text: "Leak tight or not? It's going on the pump housing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: function
  - text: "Good for assembly? Fitters are waiting on it."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Can we put this block together with the cover plate and screw it down? Check what assembly needs."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Good to ship? Customer wants it fully to drawing."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: function
  - text: "Complete inspection of L2A, all characteristics."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT, G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT, CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: whole
  - text: "Check the 34 mm spacing between the first two bolt holes."
    required: [S-H12]
    style: ordinal
  - text: "The 24 mm pitch from hole 2 up to hole 3 on the big mounting face - is it on size?"
    required: [S-H23]
    style: reference
  - text: "Is the 50 x 40 face with the bolt holes flat?"
    required: [A-FLAT]
    style: geometry
  - text: "How long is the groove on the long sealing face? Should be 30."
    required: [G1-LEN]
    style: synonym
  - text: "Seal groove width and depth please."
    required: [G1-WID, G1-DEPTH]
    style: multi
  - text: "Is the channel along the lower half of the sealing face parallel to spec?"
    required: [G1-PAR]
    style: geometry
  - text: "The 50 x 30 side with the groove: check it isn't twisted, and look for any dings in it."
    required: [B-FLAT, B-DENT]
    style: geometry
  - text: "scratch depth on the sealing side"
    required: [B-DENT]
    style: terse
  - text: "Hole 3 - bore size only."
    required: [H3-DIA]
    style: reference
  - text: "#1 position"
    required: [H1-POS]
    style: terse
  - text: "Is the third bolt hole offset from where it should be?"
    required: [H3-POS]
    style: ordinal
  - text: "Check all four bolt hole diameters on the mounting face."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: synonym
  - text: "Are the four mounting holes located correctly, and are the two spacings between them correct?"
    required: [H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23]
    style: multi
  - text: "⌖ 0.1 on H2 and H4 only."
    required: [H2-POS, H4-POS]
    style: gdt
  - text: "◎ on the first counterbore, 0.1 max."
    required: [CB1-COAX]
    style: gdt
  - text: "Counterbore diameters on the end face with the screw seats - the ⌀10 on both."
    required: [CB1-OD, CB2-OD]
    style: geometry
  - text: "Inner diameter of the second counterbored hole, nothing else."
    required: [CB2-ID]
    style: ordinal
  - text: "How deep are the counterbores on face C, and do they match each other?"
    required: [CB1-SEAT, CB2-SEAT, CB-CONS]
    style: multi
  - text: "Is CB1 in the right place, and is its counterbore running true to the hole?"
    required: [CB1-POS, CB1-COAX]
    style: multi
  - text: "CB2 pos"
    required: [CB2-POS]
    style: terse
  - text: "Everything the drawing asks on the end face with the two counterbored holes."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS, CB2-OD, CB2-ID, CB2-SEAT, CB2-POS, CB-CONS]
    style: geometry
  - text: "All of CB1: both diameters, the seat depth, position and coaxiality."
    required: [CB1-OD, CB1-ID, CB1-SEAT, CB1-COAX, CB1-POS]
    style: multi
  - text: "Everything on the sealing face, groove included."
    required: [G1-LEN, G1-WID, G1-DEPTH, G1-PAR, B-FLAT, B-DENT]
    style: geometry
  - text: "diamter of H4"
    required: [H4-DIA]
    style: typo
  - text: "groove lenght and flatnes of face B"
    required: [G1-LEN, B-FLAT]
    style: typo
  - text: "chek the counterbore seat consistancy between the two screw seats"
    required: [CB-CONS]
    style: typo
  - text: "Good morning, would you be so kind as to check the flatness of the mounting face and the size of hole 1? Thanks in advance."
    required: [A-FLAT, H1-DIA]
    style: polite
  - text: "Please measure how deep the seal groove is. Only the depth, the rest was checked on the last part."
    required: [G1-DEPTH]
    style: polite
  - text: "Cap screws sitting proud on the end cover. Check the seat depth on both counterbores."
    required: [CB1-SEAT, CB2-SEAT]
    style: slang
  - text: "mounting face flat + bolt holes on size"
    required: [A-FLAT, H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: terse
  - text: "O-ring keeps getting pinched. Check the groove width and whether the sealing face has any damage."
    required: [G1-WID, B-DENT]
    style: mixed
  - text: "Incoming inspection, customer side: verify the bolt pattern (size, position and both spacings) and the flatness of datum face A-P. Nothing else for now."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, S-H12, S-H23, A-FLAT]
    style: mixed
  - text: "Check the width and depth of the short marker slot on face D."
    refuse: true
    style: refusal
    why: marker slot M1 on face_D has no requirements
  - text: "Diameter of the two plain holes on face E, the end without counterbores."
    refuse: true
    style: refusal
    why: holes M2 and M3 on face_E have no requirements
  - text: "Check the spacing between hole 1 and hole 4 on the mounting face."
    refuse: true
    style: refusal
    why: spacing is only required for H1-H2 and H2-H3, not H1-H4
  - text: "Is the big face with the three small marker holes flat?"
    refuse: true
    style: refusal
    why: face_F has no flatness requirement
  - text: "Check the overall 50 x 40 x 30 block size."
    refuse: true
    style: refusal
    why: no requirement covers the overall block dimensions
  - text: "Is CB2 concentric with its through hole?"
    refuse: true
    style: refusal
    why: coaxiality is only required on CB1, not CB2
  - text: "Measure the seal groove depth and the surface finish on the sealing face."
    refuse: true
    style: refusal
    why: no requirement covers surface finish
  - text: "Run a thread gauge through the four bolt holes on the mounting face."
    refuse: true
    style: refusal
    why: the sheet has no threads
  - text: "Anodise colour on the mounting face OK?"
    refuse: true
    style: refusal
    why: no requirement covers coating or colour
