# As-built reference values of the cylinder L2A flange disc (specimen C2A-001). Bolt-hole centres
# are off basic by 0.008-0.012 mm (true position 0.017-0.024 mm), CB1's inner bore is off the
# seat's axis by (-0.012, 0.009) mm (coaxiality 0.030 mm), the bores differ by 0.016 mm (BORE-CONS),
# G1's floor falls 0.010 mm end to end, end_A bows 0.013 mm and end_B 0.011 mm, and end_B carries
# one dent 0.040 mm deep. The clocking hole K1 and the non-inspected features are as nominal.
schema: frame-specimen/1
id: cylinder-l2a-c001
specification: cylinder-l2a
regions:
  end_A:
    flatness_bow_mm: 0.013
    features:
      CB1: {outer_diameter_mm: 13.990, seat_depth_mm: 2.993, diameter_mm: 8.006, depth_mm: 8.010,
            inner_offset_u_mm: -0.012, inner_offset_v_mm: 0.009}
      H1: {center_u_mm: 40.991, center_v_mm: 25.006, diameter_mm: 5.992}
      H2: {center_u_mm: 25.007, center_v_mm: 40.992, diameter_mm: 6.009}
      H3: {center_u_mm: 8.994, center_v_mm: 24.992, diameter_mm: 5.995}
      H4: {center_u_mm: 25.010, center_v_mm: 9.007, diameter_mm: 6.013}
  end_B:
    flatness_bow_mm: 0.011
    features:
      CB2: {outer_diameter_mm: 13.011, seat_depth_mm: 2.491, diameter_mm: 7.990, depth_mm: 6.990}
      G1: {center_u_mm: 35.965, center_v_mm: 14.036, length_mm: 9.985, width_mm: 2.990, depth_mm: 1.508,
           floor_tilt_mm: 0.010}
    dents:
      - {center_u_mm: 15.1, center_v_mm: 34.9, radius_mm: 2.5, depth_mm: 0.040}
