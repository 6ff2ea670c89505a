# As-built reference values of a conforming cube-l1 part (specimen S001), as an independent
# reference instrument would report them. Unlisted features are as nominal. H4 is deliberately
# near the cube-l1 limit and outside the cube-l1-fail limit (matched PASS/FAIL pair).
schema: frame-specimen/1
id: cube-l1-s001
specification: cube-l1
regions:
  face_A:
    flatness_bow_mm: 0.008
    features:
      H1: {center_u_mm: 8.012, center_v_mm: 7.990, diameter_mm: 6.012}
      H2: {center_u_mm: 31.995, center_v_mm: 8.010, diameter_mm: 5.991}
      H3: {center_u_mm: 32.008, center_v_mm: 32.006, diameter_mm: 6.008}
      H4: {center_u_mm: 7.994, center_v_mm: 32.011, diameter_mm: 6.032}
  face_B:
    flatness_bow_mm: 0.006
    features:
      H5: {center_u_mm: 20.010, center_v_mm: 19.992, diameter_mm: 8.014, depth_mm: 6.012}
