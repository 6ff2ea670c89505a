# As-built reference values of the CNC manifold (specimen CM-001), as dedicated reference
# instruments would report them. Every dimension deviates a few µm from nominal; bolt-hole
# centres are off basic by 9-17 µm (true position 0.017-0.034 mm, H3 the largest); the supply
# port's bore is 13 µm off its seat axis (coaxiality 0.027 mm) and the two port bores differ by
# 0.014 mm in diameter (PORT-CONS); the seal groove's floor falls 0.014 mm end to end
# (parallelism); the sealing face bows 0.008 mm and carries one dent 0.040 mm deep, 1.5 mm in
# radius (kept small in area so that the robust flatness band reads the bow); the step is
# 5.012 mm high and the clamp seats differ by 0.016 mm in depth (CB-CONS); the mounting face
# bows 0.012 mm.
schema: frame-specimen/1
id: cnc-manifold-001
specification: cnc-manifold
regions:
  face_A:
    flatness_bow_mm: 0.012
    features:
      H1: {center_u_mm: 8.007, center_v_mm: 7.994, diameter_mm: 6.009}
      H2: {center_u_mm: 32.010, center_v_mm: 8.008, diameter_mm: 5.992}
      H3: {center_u_mm: 31.990, center_v_mm: 32.014, diameter_mm: 6.011}
      H4: {center_u_mm: 8.005, center_v_mm: 31.993, diameter_mm: 5.994}
      CB1: {center_u_mm: 20.008, center_v_mm: 19.994, outer_diameter_mm: 10.012, seat_depth_mm: 3.010,
            diameter_mm: 6.010, depth_mm: 9.015, inner_offset_u_mm: 0.009, inner_offset_v_mm: -0.010}
  face_B:
    flatness_bow_mm: 0.008
    features:
      G1: {center_u_mm: 20.006, center_v_mm: 10.004, length_mm: 24.030, width_mm: 4.012, depth_mm: 2.008,
           floor_tilt_mm: 0.014}
      CB2: {center_u_mm: 20.006, center_v_mm: 27.008, outer_diameter_mm: 9.992, seat_depth_mm: 2.994,
            diameter_mm: 5.996, depth_mm: 9.010}
    dents:
      - {center_u_mm: 32.0, center_v_mm: 30.0, radius_mm: 1.5, depth_mm: 0.040}
  face_C:
    flatness_bow_mm: 0.006
    features:
      S1: {height_mm: 5.012}
      CB3: {center_u_mm: 10.008, center_v_mm: 11.995, outer_diameter_mm: 10.010, seat_depth_mm: 3.008,
            diameter_mm: 5.994, depth_mm: 9.020}
      CB4: {center_u_mm: 9.994, center_v_mm: 28.007, outer_diameter_mm: 9.991, seat_depth_mm: 2.992,
            diameter_mm: 6.009}
      H5: {center_u_mm: 20.006, center_v_mm: 19.995, diameter_mm: 6.009}
  face_D:
    flatness_bow_mm: 0.005
  face_E:
    flatness_bow_mm: 0.005
  face_F:
    flatness_bow_mm: 0.004
