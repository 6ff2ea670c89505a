# As-built reference values of the L1 L-bracket (specimen B101), as dedicated reference
# instruments would report them. Every feature deviates a few µm from nominal; mounting hole 3
# is 0.0225 mm off basic (true position 0.045); counterbore 1's inner bore is off its seat's axis
# by (0.016, -0.012) mm (coaxiality 0.040); the two seats differ by 0.024 mm in depth; the
# groove floor falls 0.012 mm end to end; the upright face carries one dent 0.035 mm deep.
# Note: the service's flatness (robust 0.5 %..99.5 % band of the host residuals) keeps the
# dent's shallow rim, so it reads about bow + half the dent depth on the datum face; the dent
# is kept shallow (and the flatness limit wide) so that reading stays inside the limit.
schema: frame-specimen/1
id: bracket-l1-b101
specification: bracket-l1
regions:
  base_top:
    flatness_bow_mm: 0.012
    features:
      H1: {center_u_mm: 8.006, center_v_mm: 7.996, diameter_mm: 6.608}
      H2: {center_u_mm: 41.995, center_v_mm: 8.008, diameter_mm: 6.594}
      H3: {center_u_mm: 42.018, center_v_mm: 24.0135, diameter_mm: 6.611}
      H4: {center_u_mm: 7.996, center_v_mm: 23.993, diameter_mm: 6.596}
  upright_front:
    flatness_bow_mm: 0.009
    features:
      CB1: {center_u_mm: 10.008, center_v_mm: 19.995, outer_diameter_mm: 10.012, seat_depth_mm: 3.012,
            diameter_mm: 5.993, inner_offset_u_mm: 0.016, inner_offset_v_mm: -0.012}
      CB2: {center_u_mm: 39.994, center_v_mm: 20.006, outer_diameter_mm: 9.991, seat_depth_mm: 2.988,
            diameter_mm: 6.007}
      G1: {center_u_mm: 25.005, center_v_mm: 8.004, length_mm: 20.020, width_mm: 4.015, depth_mm: 1.507,
           floor_tilt_mm: 0.012}
    dents:
      - {center_u_mm: 25.0, center_v_mm: 21.0, radius_mm: 2.0, depth_mm: 0.035}
