# A MODEL curve, not digitised measurements: the Fairley & Griffin (1989) single-degree-of-freedom fit to
# the mean normalised apparent mass of 60 subjects, evaluated by make_fairley_griffin_1dof.py (README.md).
quantity: AM_seat_pan_z
posture: normal-no-backrest
input: seat:z
# normal-no-backrest's buttock and viscera springs were fitted to the same f0 and zeta (the am_normalised_1dof
# target, models/README.md): this comparison is not independent evidence.
fitted: false
normalised: true
source: >-
  Fairley & Griffin (1989) J. Biomechanics 22(2):81-94, 1-DoF model of the mean normalised apparent mass
  (f0 = 5.0 Hz, zeta = 0.475, as cited in the Biomedical Engineering and Design Handbook vol. 1 ch. 11 p. 272),
  evaluated with m0 = 0 (assumed)
note: >-
  Model curve evaluated by make_fairley_griffin_1dof.py, not measurements. The source does not give the share
  of the mass moving with the seat (m0); m0 = 0 is an assumption, so the curve's high-frequency tail is not
  the measured one. The vibration magnitude is not given in the reference we have, so it is not stated.
  No acceptance criterion: the comparison is informational.
