# As-built reference values of the L2B gusseted L-bracket (specimen B301), as dedicated
# reference instruments would report them. Changed vs L1: the faces between the gussets (40 mm
# long), the blind mounting holes on a 24 mm pattern, the thick upright. Mounting hole 1 is
# 0.021 mm off basic (true position 0.042); counterbore 2 is 0.017 mm off basic (true position
# 0.034); counterbore 1's inner bore is off its seat's axis by (-0.012, 0.016) mm (coaxiality
# 0.040); the seats differ by 0.026 mm in depth; the groove floor falls 0.011 mm end to end;
# the mounting face is bowed 0.014 mm; the datum face carries one dent 0.03 mm deep.
# Note: the service's flatness (robust 0.5 %..99.5 % band of the host residuals) keeps the
# dent's shallow rim, so it reads about bow + half the dent depth on the datum face; the dent
# is kept shallow (and the flatness limit wide) so that reading stays inside the limit.
schema: frame-specimen/1
id: bracket-l2b-b301
specification: bracket-l2b
regions:
  base_top:
    flatness_bow_mm: 0.014
    features:
      H1: {center_u_mm: 8.0168, center_v_mm: 8.0126, diameter_mm: 6.607}
      H2: {center_u_mm: 31.995, center_v_mm: 7.994, diameter_mm: 6.593}
      H3: {center_u_mm: 32.006, center_v_mm: 32.005, diameter_mm: 6.604}
      H4: {center_u_mm: 7.994, center_v_mm: 31.996, diameter_mm: 6.611}
  upright_front:
    flatness_bow_mm: 0.008
    features:
      CB1: {center_u_mm: 10.005, center_v_mm: 17.994, outer_diameter_mm: 10.011, seat_depth_mm: 3.014,
            diameter_mm: 5.992, inner_offset_u_mm: -0.012, inner_offset_v_mm: 0.016}
      CB2: {center_u_mm: 29.992, center_v_mm: 18.015, outer_diameter_mm: 9.989, seat_depth_mm: 2.988,
            diameter_mm: 6.009}
      G1: {center_u_mm: 20.004, center_v_mm: 6.996, length_mm: 16.018, width_mm: 4.012, depth_mm: 1.508,
           floor_tilt_mm: 0.011}
    dents:
      - {center_u_mm: 20.0, center_v_mm: 24.0, radius_mm: 2.0, depth_mm: 0.03}
