# impedance_qp on slope_down.yaml's 30 degree decline (falling towards +x): the contact
# normal is R_y(+30 deg) z = (sin 30, 0, cos 30), by configuration (no perception).
contact:
  normal: [0.5, 0.0, 0.8660254037844386]
