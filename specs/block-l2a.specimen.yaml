# As-built reference values of block L2A (specimen BL2A-001), the 50 x 40 x 30 mm rectangular
# block. Every dimension deviates a few µm from nominal; bolt-hole centres are off basic by
# 6-19 µm (true position 0.012-0.038 mm, H2 the largest); the 30 mm seal groove's floor falls
# 0.016 mm end to end (parallelism); the sealing face bows 0.008 mm and carries one dent 0.040 mm
# deep, 2 mm in radius (defect depth); the mounting face bows 0.013 mm; the counterbore seats
# differ by 0.022 mm in depth (consistency) and CB1's bore is 14 µm off its seat axis (coaxiality
# 0.028 mm).
schema: frame-specimen/1
id: block-l2a-001
specification: block-l2a
regions:
  face_A:
    flatness_bow_mm: 0.013
    features:
      H1: {center_u_mm: 7.995, center_v_mm: 8.004, diameter_mm: 6.010}
      H2: {center_u_mm: 42.015, center_v_mm: 7.988, diameter_mm: 5.991}
      H3: {center_u_mm: 41.994, center_v_mm: 32.008, diameter_mm: 6.006}
      H4: {center_u_mm: 8.005, center_v_mm: 31.997, diameter_mm: 5.993}
  face_B:
    flatness_bow_mm: 0.008
    features:
      G1: {center_u_mm: 24.995, center_v_mm: 10.005, length_mm: 30.025, width_mm: 3.990, depth_mm: 2.010,
           floor_tilt_mm: 0.016}
    dents:
      - {center_u_mm: 25.0, center_v_mm: 22.0, radius_mm: 2.0, depth_mm: 0.040}
  face_C:
    flatness_bow_mm: 0.006
    features:
      CB1: {center_u_mm: 11.994, center_v_mm: 15.007, outer_diameter_mm: 10.010, seat_depth_mm: 2.990,
            diameter_mm: 6.008, depth_mm: 8.985, inner_offset_u_mm: -0.012, inner_offset_v_mm: 0.007}
      CB2: {center_u_mm: 28.006, center_v_mm: 14.995, outer_diameter_mm: 9.988, seat_depth_mm: 3.012,
            diameter_mm: 5.993}
  face_D:
    flatness_bow_mm: 0.005
  face_E:
    flatness_bow_mm: 0.005
  face_F:
    flatness_bow_mm: 0.006
