# As-built reference values of the cylinder L1 (specimen C1-001). Every inspected feature deviates
# by a few um from nominal: bolt-hole centres are off basic by 0.009-0.011 mm (true position
# 0.020-0.022 mm), CB1's inner bore is off the seat's axis by (0.010, -0.012) mm (coaxiality
# 0.031 mm), the two bores differ by 0.018 mm in diameter (BORE-CONS), G1's floor falls 0.012 mm
# end to end, end_A bows 0.012 mm and end_B 0.010 mm, and end_B carries one dent 0.045 mm deep.
# The clocking hole K1 is as nominal, so the datum frame it clocks is the nominal one.
schema: frame-specimen/1
id: cylinder-l1-c001
specification: cylinder-l1
regions:
  end_A:
    flatness_bow_mm: 0.012
    features:
      CB1: {outer_diameter_mm: 14.012, seat_depth_mm: 3.008, diameter_mm: 7.992, depth_mm: 9.010,
            inner_offset_u_mm: 0.010, inner_offset_v_mm: -0.012}
      H1: {center_u_mm: 40.008, center_v_mm: 23.994, diameter_mm: 6.012}
      H2: {center_u_mm: 23.995, center_v_mm: 40.009, diameter_mm: 5.991}
      H3: {center_u_mm: 8.010, center_v_mm: 24.004, diameter_mm: 6.007}
      H4: {center_u_mm: 23.993, center_v_mm: 7.992, diameter_mm: 5.994}
  end_B:
    flatness_bow_mm: 0.010
    features:
      CB2: {outer_diameter_mm: 12.992, seat_depth_mm: 2.506, diameter_mm: 8.010, depth_mm: 8.012}
      G1: {center_u_mm: 24.005, center_v_mm: 12.004, length_mm: 16.020, width_mm: 3.012, depth_mm: 1.506,
           floor_tilt_mm: 0.012}
    dents:
      - {center_u_mm: 33.0, center_v_mm: 34.0, radius_mm: 2.5, depth_mm: 0.045}
  mantle:
    flatness_bow_mm: 0.0
