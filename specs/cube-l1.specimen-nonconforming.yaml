# As-built reference values of a nonconforming cube-l1 part (specimen S002): bolt hole H2 is
# undersize (5.930 against 6.000 ± 0.050) and the locating bore H5 is too deep (6.080 against
# 6.000 ± 0.050). Everything else conforms.
schema: frame-specimen/1
id: cube-l1-s002
specification: cube-l1
regions:
  face_A:
    flatness_bow_mm: 0.010
    features:
      H1: {center_u_mm: 8.006, center_v_mm: 8.004, diameter_mm: 6.004}
      H2: {center_u_mm: 32.010, center_v_mm: 7.992, diameter_mm: 5.930}
      H3: {center_u_mm: 31.990, center_v_mm: 32.004, diameter_mm: 6.010}
      H4: {center_u_mm: 8.003, center_v_mm: 31.996, diameter_mm: 5.996}
  face_B:
    flatness_bow_mm: 0.007
    features:
      H5: {center_u_mm: 19.995, center_v_mm: 20.004, diameter_mm: 8.010, depth_mm: 6.080}
