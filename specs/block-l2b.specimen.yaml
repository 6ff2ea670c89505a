# As-built reference values of block L2B (specimen BL2B-001), the chamfered 40 mm block with
# 38 mm flat faces. Every dimension deviates a few µm from nominal; bolt-hole centres are off basic
# by 5-18 µm (true position 0.010-0.036 mm, H4 the largest); the seal groove's floor falls
# 0.013 mm end to end (parallelism); the sealing face bows 0.007 mm and carries two dents, 0.038
# and 0.015 mm deep (defect depth 0.038); the mounting face bows 0.011 mm; the counterbore seats
# differ by 0.021 mm in depth (consistency) and CB1's bore is 14 µm off its seat axis (coaxiality
# 0.028 mm). The pilot hole and the marker features are as designed.
schema: frame-specimen/1
id: block-l2b-001
specification: block-l2b
regions:
  face_A:
    flatness_bow_mm: 0.011
    features:
      H1: {center_u_mm: 9.004, center_v_mm: 8.997, diameter_mm: 5.991}
      H2: {center_u_mm: 28.992, center_v_mm: 9.007, diameter_mm: 6.009}
      H3: {center_u_mm: 29.006, center_v_mm: 29.008, diameter_mm: 5.994}
      H4: {center_u_mm: 9.010, center_v_mm: 28.985, diameter_mm: 6.011}
  face_B:
    flatness_bow_mm: 0.007
    features:
      G1: {center_u_mm: 19.004, center_v_mm: 27.995, length_mm: 23.975, width_mm: 4.010, depth_mm: 1.992,
           floor_tilt_mm: 0.013}
    dents:
      - {center_u_mm: 13.0, center_v_mm: 11.0, radius_mm: 2.0, depth_mm: 0.038}
      - {center_u_mm: 27.0, center_v_mm: 12.0, radius_mm: 1.5, depth_mm: 0.015}
  face_C:
    flatness_bow_mm: 0.006
    features:
      CB1: {center_u_mm: 11.007, center_v_mm: 10.995, outer_diameter_mm: 9.990, seat_depth_mm: 3.011,
            diameter_mm: 6.010, depth_mm: 9.015, inner_offset_u_mm: 0.008, inner_offset_v_mm: 0.0115}
      CB2: {center_u_mm: 26.995, center_v_mm: 27.006, outer_diameter_mm: 10.008, seat_depth_mm: 2.990,
            diameter_mm: 5.992}
  face_D:
    flatness_bow_mm: 0.005
  face_E:
    flatness_bow_mm: 0.005
  face_F:
    flatness_bow_mm: 0.004
