# impedance_qp on slope_up.yaml's 30 degree incline (rising towards +x): the contact
# normal of the QP's friction pyramid is the slope's, R_y(-30 deg) z = (-sin 30, 0, cos 30),
# given by configuration as in the paper (no perception). Everything else: the defaults.
contact:
  normal: [-0.5, 0.0, 0.8660254037844386]
