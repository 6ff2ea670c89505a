# As-built reference values of the stepped block L2B (specimen S2B-001): the L1 roles with other
# deviations. CB1's inner bore is off the seat axis by (0.011, 0.007) mm (coaxiality 0.0261);
# the seats differ by 0.013 mm (consistency); the 6 mm riser is 0.011 mm short; the rebate step
# S2 (not inspected) is 0.02 mm deep of nominal; G1's floor falls 0.014 mm end to end; the guide
# face bows 0.010 mm; the sealing face bows 0.012 mm and carries a 0.050 mm deep dent of radius
# 1.0 mm (defect depth) and a shallower one, both small in area (< 0.5 % of the flatness domain)
# so that the robust flatness band reads the bow, as the reference value (flatness = bow)
# assumes. Other non-inspected features are as nominal.
schema: frame-specimen/1
id: stepped-l2b-s001
specification: stepped-l2b
regions:
  face_A:
    flatness_bow_mm: 0.006
    features:
      S1: {height_mm: 5.989}
      S2: {height_mm: 3.020}
      CB1: {center_u_mm: 9.007, center_v_mm: 9.994, outer_diameter_mm: 9.990, seat_depth_mm: 2.994,
            diameter_mm: 6.010, depth_mm: 9.015, inner_offset_u_mm: 0.011, inner_offset_v_mm: 0.007}
      CB2: {center_u_mm: 21.994, center_v_mm: 10.008, outer_diameter_mm: 10.009, seat_depth_mm: 3.007,
            diameter_mm: 5.993}
      H1: {center_u_mm: 8.993, center_v_mm: 27.005, diameter_mm: 6.009, depth_mm: 5.990}
      H2: {center_u_mm: 22.008, center_v_mm: 26.996, diameter_mm: 5.994}
  face_B:
    flatness_bow_mm: 0.010
    features:
      G1: {center_u_mm: 18.005, center_v_mm: 7.996, length_mm: 24.025, width_mm: 4.010, depth_mm: 1.993,
           floor_tilt_mm: 0.014}
      G2: {center_u_mm: 17.996, center_v_mm: 19.004, length_mm: 23.978, width_mm: 3.992, depth_mm: 2.008}
  face_C:
    flatness_bow_mm: 0.012
    dents:
      - {center_u_mm: 16.0, center_v_mm: 14.0, radius_mm: 1.0, depth_mm: 0.050}
      - {center_u_mm: 28.0, center_v_mm: 8.0, radius_mm: 0.8, depth_mm: 0.018}
