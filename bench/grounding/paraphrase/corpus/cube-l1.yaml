workpiece: cube-l1
instructions:
  - text: "Hole 3 on the bolt face - is it sitting where the drawing puts it?"
    required: [H3-POS]
    style: reference
  - text: "Measure the diameter of H2. Only that one, nothing else."
    required: [H2-DIA]
    style: reference
  - text: "How big is hole number 4?"
    required: [H4-DIA]
    style: reference
  - text: "Just run B-FLAT for me please, nothing else on this one."
    required: [B-FLAT]
    style: reference
  - text: "check the bore size on the face that has the single big hole in the middle"
    required: [H5-DIA]
    style: geometry
  - text: "How deep is the big centre bore?"
    required: [H5-DEPTH]
    style: synonym
  - text: "Is the face with the four bolt holes warped at all?"
    required: [A-FLAT]
    style: synonym
  - text: "Check the flatness of the face carrying the large locating bore."
    required: [B-FLAT]
    style: geometry
  - text: "Can the fitters assemble this one or not? Check what the drawing needs for assembly."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, A-FLAT, H5-DIA, H5-DEPTH]
    style: function
  - text: "Full inspection please - every callout on the print."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, A-FLAT, H5-DIA, H5-DEPTH, B-FLAT]
    style: whole
  - text: "Customer wants a full conformance report on this cube before they accept the lot."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, A-FLAT, H5-DIA, H5-DEPTH, B-FLAT]
    style: function
  - text: "On the bolt pattern face, the third hole: what diameter did it come out at?"
    required: [H3-DIA]
    style: ordinal
  - text: "First hole - position and size both."
    required: [H1-DIA, H1-POS]
    style: ordinal
  - text: "second hole, is it located correctly?"
    required: [H2-POS]
    style: ordinal
  - text: "Check the ⌀6 on all four bolt holes."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: synonym
  - text: "⌖ all four holes on face A, 0.1 to A|B|C."
    required: [H1-POS, H2-POS, H3-POS, H4-POS]
    style: gdt
  - text: "⏥ 0.03 on face A"
    required: [A-FLAT]
    style: gdt
  - text: "Is the ⌀8 bore within ±0.05?"
    required: [H5-DIA]
    style: gdt
  - text: "Check the flatness of face A and the depth of the bore on face B."
    required: [A-FLAT, H5-DEPTH]
    style: multi
  - text: "Is the face that takes the locating bore flat, and is the bore itself the right diameter?"
    required: [B-FLAT, H5-DIA]
    style: multi
  - text: "Check that the bolt pattern face is planar and that the bolt holes are the right size."
    required: [A-FLAT, H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: multi
  - text: "Could you please measure the diameter and the depth of the locating bore? Thank you very much."
    required: [H5-DIA, H5-DEPTH]
    style: polite
  - text: "Hello, when you get a moment would you kindly check whether both the bolt face and the bore face are flat to drawing? Cheers."
    required: [A-FLAT, B-FLAT]
    style: polite
  - text: "H4 pos"
    required: [H4-POS]
    style: terse
  - text: "bore dia + depth, face B"
    required: [H5-DIA, H5-DEPTH]
    style: terse
  - text: "diamter of hole #2 and #4"
    required: [H2-DIA, H4-DIA]
    style: typo
  - text: "flatnes on face A and face B pls"
    required: [A-FLAT, B-FLAT]
    style: typo
  - text: "is the locating bore oversize? dowel drops straight in"
    required: [H5-DIA]
    style: slang
  - text: "Gauge the four 6 mm holes with the pins - go/no-go on size, that's all."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA]
    style: slang
  - text: "Does the bolt face rock on the surface plate?"
    required: [A-FLAT]
    style: slang
  - text: "Are the bolt holes drilled in the right spots? Check their size while you're at it."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS]
    style: mixed
  - text: "Everything on the face with the four holes."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, A-FLAT]
    style: geometry
  - text: "Do everything the drawing asks for on the face with the one big bore."
    required: [H5-DIA, H5-DEPTH, B-FLAT]
    style: geometry
  - text: "Hole 1 and hole 3 only, the diagonal pair - positions, no diameters."
    required: [H1-POS, H3-POS]
    style: reference
  - text: "The hole at u=32, v=8 on the bolt face looks offset. Check where it is."
    required: [H2-POS]
    style: geometry
  - text: "Customer complaint: locating pin won't seat fully in the centre bore. Check the bore size and how deep it goes."
    required: [H5-DIA, H5-DEPTH]
    style: mixed
  - text: "Incoming goods: verify the hole pattern positions against A|B|C and the flatness of datum face A. Diameters were checked at the supplier, skip them."
    required: [H1-POS, H2-POS, H3-POS, H4-POS, A-FLAT]
    style: mixed
  - text: "Everything on the drawing except the flatness of face B."
    required: [H1-DIA, H2-DIA, H3-DIA, H4-DIA, H1-POS, H2-POS, H3-POS, H4-POS, A-FLAT, H5-DIA, H5-DEPTH]
    style: whole
  - text: "Check the depth of the four bolt holes."
    refuse: true
    style: refusal
    why: the bolt holes H1-H4 have diameter and position requirements but no depth requirement
  - text: "Is the big centre bore in the right place on its face?"
    refuse: true
    style: refusal
    why: H5 has diameter and depth requirements but no position requirement
  - text: "Measure the diameter of the little marker hole near the corner of face C."
    refuse: true
    style: refusal
    why: marker hole M1 has no requirements
  - text: "Check the flatness of the plain face with no holes."
    refuse: true
    style: refusal
    why: face_F has no flatness (or any) requirement
  - text: "What is the surface roughness on face A?"
    refuse: true
    style: refusal
    why: no requirement covers surface finish
  - text: "Check the flatness of face A and then deburr the four holes."
    refuse: true
    style: refusal
    why: deburring is an operation, not an inspection on this drawing
  - text: "Measure the locating bore diameter and do a hardness check on the cube."
    refuse: true
    style: refusal
    why: no requirement covers hardness
  - text: "Is the thread in hole 2 good?"
    refuse: true
    style: refusal
    why: the sheet has no threads
  - text: "How many marker holes are there on face E? Count them."
    refuse: true
    style: refusal
    why: counting features is not a requirement on the drawing
