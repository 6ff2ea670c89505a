# As-built reference values of the stepped block L1 (specimen S1-001). Every inspected feature
# deviates a few µm from nominal; CB1's inner bore is off the seat axis by (0.010, -0.006) mm
# (coaxiality 0.0233); the seats differ by 0.012 mm (consistency); G1's floor falls 0.012 mm end
# to end; the guide face bows 0.012 mm; the sealing face bows 0.010 mm and carries a 0.045 mm
# deep dent of radius 1.0 mm (defect depth) and a shallower one. The dents are kept small in area
# (< 0.5 % of the flatness domain) so that the robust flatness band reads the bow, as the
# reference value (flatness = bow) assumes.
schema: frame-specimen/1
id: stepped-l1-s001
specification: stepped-l1
regions:
  face_A:
    flatness_bow_mm: 0.006
    features:
      S1: {height_mm: 5.012}
      CB1: {center_u_mm: 10.006, center_v_mm: 12.004, outer_diameter_mm: 10.012, seat_depth_mm: 3.008,
            diameter_mm: 5.994, depth_mm: 9.020, inner_offset_u_mm: 0.010, inner_offset_v_mm: -0.006}
      CB2: {center_u_mm: 25.995, center_v_mm: 12.006, outer_diameter_mm: 9.991, seat_depth_mm: 2.996,
            diameter_mm: 6.009}
      H1: {center_u_mm: 10.008, center_v_mm: 29.995, diameter_mm: 6.010, depth_mm: 6.012}
      H2: {center_u_mm: 26.006, center_v_mm: 30.004, diameter_mm: 5.993}
  face_B:
    flatness_bow_mm: 0.012
    features:
      G1: {center_u_mm: 20.006, center_v_mm: 9.004, length_mm: 24.030, width_mm: 4.012, depth_mm: 2.006,
           floor_tilt_mm: 0.012}
      G2: {center_u_mm: 19.994, center_v_mm: 21.003, length_mm: 23.980, width_mm: 3.994, depth_mm: 1.995}
  face_C:
    flatness_bow_mm: 0.010
    dents:
      - {center_u_mm: 14.0, center_v_mm: 20.0, radius_mm: 1.0, depth_mm: 0.045}
      - {center_u_mm: 28.0, center_v_mm: 10.0, radius_mm: 0.8, depth_mm: 0.020}
