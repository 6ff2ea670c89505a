# As-built reference values of block L1 (specimen BL1-001), as dedicated reference instruments
# would report them. Every dimension deviates a few µm from nominal; bolt-hole centres are off
# basic by 7-20 µm (true position 0.014-0.040 mm, H3 the largest); the seal groove's floor falls
# 0.014 mm end to end (parallelism); the sealing face carries one dent 0.035 mm deep, 2 mm in
# radius (defect depth) and bows 0.008 mm; the mounting face bows 0.012 mm; the counterbore seats
# differ by 0.020 mm in depth (consistency) and CB1's bore is 13 µm off its seat axis (coaxiality
# 0.026 mm).
schema: frame-specimen/1
id: block-l1-001
specification: block-l1
regions:
  face_A:
    flatness_bow_mm: 0.012
    features:
      H1: {center_u_mm: 8.006, center_v_mm: 7.995, diameter_mm: 6.008}
      H2: {center_u_mm: 32.010, center_v_mm: 8.008, diameter_mm: 5.992}
      H3: {center_u_mm: 31.988, center_v_mm: 32.016, diameter_mm: 6.012}
      H4: {center_u_mm: 8.004, center_v_mm: 31.994, diameter_mm: 5.995}
  face_B:
    flatness_bow_mm: 0.008
    features:
      G1: {center_u_mm: 20.006, center_v_mm: 12.004, length_mm: 24.030, width_mm: 4.012, depth_mm: 2.008,
           floor_tilt_mm: 0.014}
    dents:
      - {center_u_mm: 20.0, center_v_mm: 29.0, radius_mm: 2.0, depth_mm: 0.035}
  face_C:
    flatness_bow_mm: 0.006
    features:
      CB1: {center_u_mm: 12.008, center_v_mm: 19.994, outer_diameter_mm: 10.012, seat_depth_mm: 3.012,
            diameter_mm: 5.994, depth_mm: 9.020, inner_offset_u_mm: 0.010, inner_offset_v_mm: -0.008}
      CB2: {center_u_mm: 27.994, center_v_mm: 20.007, outer_diameter_mm: 9.991, seat_depth_mm: 2.992,
            diameter_mm: 6.009}
  face_D:
    flatness_bow_mm: 0.005
  face_E:
    flatness_bow_mm: 0.005
  face_F:
    flatness_bow_mm: 0.004
