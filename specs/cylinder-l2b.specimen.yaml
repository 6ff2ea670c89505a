# As-built reference values of the cylinder L2B collared hub (specimen C2B-001). Bolt-hole centres
# are off basic by 0.008-0.012 mm (true position 0.018-0.023 mm), CB1's inner bore is off the
# seat's axis by (0.011, 0.011) mm (coaxiality 0.031 mm), the bores differ by 0.014 mm (BORE-CONS),
# G1's floor falls 0.011 mm end to end, end_A bows 0.010 mm and end_B 0.012 mm, and end_B carries
# one dent 0.050 mm deep. K1 and the non-inspected features (W1, S1-S4, V1) are as nominal.
schema: frame-specimen/1
id: cylinder-l2b-c001
specification: cylinder-l2b
regions:
  end_A:
    flatness_bow_mm: 0.010
    features:
      CB1: {outer_diameter_mm: 14.009, seat_depth_mm: 3.010, diameter_mm: 8.008, depth_mm: 8.990,
            inner_offset_u_mm: 0.011, inner_offset_v_mm: 0.011}
      H1: {center_u_mm: 41.009, center_v_mm: 25.005, diameter_mm: 6.010}
      H2: {center_u_mm: 24.992, center_v_mm: 41.006, diameter_mm: 5.993}
      H3: {center_u_mm: 9.007, center_v_mm: 25.008, diameter_mm: 6.006}
      H4: {center_u_mm: 24.994, center_v_mm: 8.991, diameter_mm: 5.989}
  end_B:
    flatness_bow_mm: 0.012
    features:
      CB2: {outer_diameter_mm: 12.990, seat_depth_mm: 2.508, diameter_mm: 7.994, depth_mm: 8.010}
      G1: {center_u_mm: 24.996, center_v_mm: 9.505, length_mm: 8.015, width_mm: 3.010, depth_mm: 1.493,
           floor_tilt_mm: 0.011}
    dents:
      - {center_u_mm: 11.0, center_v_mm: 25.0, radius_mm: 2.5, depth_mm: 0.050}
