# As-built reference values of the CNC flange (specimen CF-001). Every inspected feature deviates
# by a few µm from nominal: bolt-hole centres are off basic by 0.010-0.011 mm (true position
# 0.020-0.022 mm), CB1's inner bore is off the seat's axis by (0.011, -0.009) mm (coaxiality
# 0.028 mm), the pilot and seal bores differ by 0.016 mm in diameter (BORE-CONS) and the test
# ports by 0.018 mm (P-CONS), G1's floor falls 0.012 mm end to end, end_A bows 0.010 mm and
# carries one dent 0.045 mm deep on its gasket land, end_B bows 0.012 mm. The clocking hole K1
# is as nominal, so the datum frame it clocks is the nominal one.
schema: frame-specimen/1
id: cnc-flange-001
specification: cnc-flange
regions:
  end_A:
    flatness_bow_mm: 0.010
    features:
      CB1: {outer_diameter_mm: 14.010, seat_depth_mm: 3.008, diameter_mm: 8.009, depth_mm: 9.012,
            inner_offset_u_mm: 0.011, inner_offset_v_mm: -0.009}
      H1: {center_u_mm: 41.008, center_v_mm: 24.994, diameter_mm: 6.011}
      H2: {center_u_mm: 24.994, center_v_mm: 41.009, diameter_mm: 5.992}
      H3: {center_u_mm: 9.009, center_v_mm: 25.006, diameter_mm: 6.007}
      H4: {center_u_mm: 24.992, center_v_mm: 8.993, diameter_mm: 5.994}
    dents:
      - {center_u_mm: 13.5, center_v_mm: 36.5, radius_mm: 2.0, depth_mm: 0.045}
  end_B:
    flatness_bow_mm: 0.012
    features:
      CB2: {outer_diameter_mm: 12.992, seat_depth_mm: 2.506, diameter_mm: 7.993, depth_mm: 8.010}
      G1: {center_u_mm: 25.005, center_v_mm: 11.004, length_mm: 16.020, width_mm: 3.012, depth_mm: 1.506,
           floor_tilt_mm: 0.012}
      P1: {center_u_mm: 12.006, center_v_mm: 32.995, diameter_mm: 6.010}
      P2: {center_u_mm: 37.994, center_v_mm: 33.006, diameter_mm: 5.992}
  mantle:
    flatness_bow_mm: 0.0
