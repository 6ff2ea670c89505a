# As-built reference values of the L2A L-bracket (specimen B201), as dedicated reference
# instruments would report them. Changed vs L1: the thicker base and taller, thinner upright,
# the bolt pattern's rear row at v = 26 mm, and the non-inspected cable holes K1, K2 and relief
# groove R1 (built as drawn, within a few µm). Mounting hole 4 is 0.02 mm off basic (true
# position 0.040); counterbore 1's inner bore is off its seat's axis by (0.014, 0.014) mm
# (coaxiality 0.0396); the seats differ by 0.022 mm in depth; the groove floor falls 0.015 mm
# end to end; the datum face carries one dent 0.032 mm deep.
# Note: the service's flatness (robust 0.5 %..99.5 % band of the host residuals) keeps the
# dent's shallow rim, so it reads about bow + half the dent depth on the datum face; the dent
# is kept shallow (and the flatness limit wide) so that reading stays inside the limit.
schema: frame-specimen/1
id: bracket-l2a-b201
specification: bracket-l2a
regions:
  base_top:
    flatness_bow_mm: 0.013
    features:
      H1: {center_u_mm: 7.995, center_v_mm: 8.006, diameter_mm: 6.606}
      H2: {center_u_mm: 42.007, center_v_mm: 7.994, diameter_mm: 6.591}
      H3: {center_u_mm: 41.994, center_v_mm: 26.005, diameter_mm: 6.609}
      H4: {center_u_mm: 8.016, center_v_mm: 25.988, diameter_mm: 6.597}
      R1: {center_u_mm: 25.004, center_v_mm: 17.003, length_mm: 20.01, width_mm: 4.006, depth_mm: 1.004}
  upright_front:
    flatness_bow_mm: 0.010
    features:
      CB1: {center_u_mm: 9.993, center_v_mm: 20.007, outer_diameter_mm: 10.009, seat_depth_mm: 2.990,
            diameter_mm: 6.008, inner_offset_u_mm: 0.014, inner_offset_v_mm: 0.014}
      CB2: {center_u_mm: 40.006, center_v_mm: 19.995, outer_diameter_mm: 10.013, seat_depth_mm: 3.012,
            diameter_mm: 5.994}
      G1: {center_u_mm: 24.996, center_v_mm: 8.005, length_mm: 19.985, width_mm: 3.988, depth_mm: 1.494,
           floor_tilt_mm: 0.015}
      K1: {center_u_mm: 18.003, center_v_mm: 30.996, diameter_mm: 5.004}
      K2: {center_u_mm: 31.996, center_v_mm: 31.004, diameter_mm: 4.997}
    dents:
      - {center_u_mm: 25.0, center_v_mm: 22.0, radius_mm: 2.2, depth_mm: 0.032}
