# As-built reference values of the stepped block L2A (specimen S2A-001): the L1 roles with other
# deviations. CB1's inner bore is off the seat axis by (-0.008, 0.009) mm (coaxiality 0.0241);
# the seats differ by 0.014 mm (consistency); the 8 mm riser is 0.009 mm tall; G1's floor falls
# 0.010 mm end to end; the guide face bows 0.011 mm; the sealing face bows 0.013 mm and carries a
# 0.040 mm deep dent of radius 1.0 mm (defect depth) and a shallower one, both small in area
# (< 0.5 % of the flatness domain) so that the robust flatness band reads the bow, as the
# reference value (flatness = bow) assumes. Non-inspected features (drain hole, back groove,
# markers, bottom openings) are as nominal.
schema: frame-specimen/1
id: stepped-l2a-s001
specification: stepped-l2a
regions:
  face_A:
    flatness_bow_mm: 0.007
    features:
      S1: {height_mm: 8.009}
      CB1: {center_u_mm: 8.994, center_v_mm: 10.007, outer_diameter_mm: 10.010, seat_depth_mm: 3.009,
            diameter_mm: 6.008, depth_mm: 8.985, inner_offset_u_mm: -0.008, inner_offset_v_mm: 0.009}
      CB2: {center_u_mm: 24.007, center_v_mm: 9.995, outer_diameter_mm: 9.993, seat_depth_mm: 2.995,
            diameter_mm: 5.992}
      H1: {center_u_mm: 9.006, center_v_mm: 27.006, diameter_mm: 5.991, depth_mm: 6.010}
      H2: {center_u_mm: 23.995, center_v_mm: 26.994, diameter_mm: 6.011}
  face_B:
    flatness_bow_mm: 0.011
    features:
      G1: {center_u_mm: 19.995, center_v_mm: 10.005, length_mm: 23.975, width_mm: 3.990, depth_mm: 1.994,
           floor_tilt_mm: 0.010}
      G2: {center_u_mm: 20.004, center_v_mm: 21.996, length_mm: 24.022, width_mm: 4.008, depth_mm: 2.007}
  face_C:
    flatness_bow_mm: 0.013
    dents:
      - {center_u_mm: 12.0, center_v_mm: 14.0, radius_mm: 1.0, depth_mm: 0.040}
      - {center_u_mm: 22.0, center_v_mm: 24.0, radius_mm: 0.8, depth_mm: 0.015}
