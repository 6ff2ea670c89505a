# As-built reference values of the validation cube (specimen V001), as dedicated reference
# instruments would report them. Every feature deviates a little from nominal; the inner bore of
# CB1 is off the seat's axis by (0.012, -0.008) mm (coaxiality 0.0289 mm); G1's floor falls
# 0.012 mm from end to end (parallelism); face_E carries two shallow dents (defect depth 0.008);
# the deep slot G3's floor falls 0.010 mm end to end.
schema: frame-specimen/1
id: validation-cube-v001
specification: validation-cube
regions:
  face_A:
    flatness_bow_mm: 0.006
    features:
      CB1: {center_u_mm: 12.010, center_v_mm: 19.994, outer_diameter_mm: 10.012, seat_depth_mm: 3.008,
            diameter_mm: 5.994, depth_mm: 9.020, inner_offset_u_mm: 0.012, inner_offset_v_mm: -0.008}
      CB2: {center_u_mm: 27.995, center_v_mm: 20.006, outer_diameter_mm: 9.991, seat_depth_mm: 2.996,
            diameter_mm: 6.009}
  face_B:
    flatness_bow_mm: 0.005
    features:
      G1: {center_u_mm: 20.006, center_v_mm: 10.004, length_mm: 24.030, width_mm: 4.012, depth_mm: 2.006,
           floor_tilt_mm: 0.012}
      G2: {center_u_mm: 19.994, center_v_mm: 27.003, length_mm: 15.980, width_mm: 2.993, depth_mm: 1.497,
           angle_deg: 30.2}
  face_C:
    flatness_bow_mm: 0.004
    features:
      S1: {height_mm: 5.012}
      H6: {center_u_mm: 12.006, center_v_mm: 19.995, diameter_mm: 6.011}
  face_D:
    flatness_bow_mm: 0.005
    features:
      D1: {center_u_mm: 13.008, center_v_mm: 19.996, diameter_mm: 5.010, depth_mm: 8.015}
      D2: {center_u_mm: 26.994, center_v_mm: 20.005, diameter_mm: 4.993, depth_mm: 7.991}
  face_E:
    flatness_bow_mm: 0.009
    dents:
      - {center_u_mm: 14.0, center_v_mm: 26.0, radius_mm: 1.2, depth_mm: 0.008}
      - {center_u_mm: 28.0, center_v_mm: 12.0, radius_mm: 0.8, depth_mm: 0.005}
  face_F:
    flatness_bow_mm: 0.004
    features:
      G3: {center_u_mm: 19.996, center_v_mm: 20.004, width_mm: 2.508, depth_mm: 5.006, floor_tilt_mm: 0.010}
