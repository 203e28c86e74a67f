# MEASURED: the mean vertical seat-pan apparent mass of 27 subjects, Wang, Rakheja & Boileau (2004),
# no back support (NVF), as tabulated by Liang & Chiang (2008), Table 3 (README.md).
quantity: AM_seat_pan_z
posture: [normal-no-backrest]
input: seat:z
body_mass_kg: 70.8
source: >-
  Wang, Rakheja & Boileau (2004) Int. J. Industrial Ergonomics 34:289-306, mean vertical seat-pan apparent
  mass (kg) of 27 subjects, no back support (NVF), seat pan flat (0 deg); digitised points as tabulated in
  Liang & Chiang (2008) Industrial Health 46:125-137, Table 3
conditions: >-
  27 subjects (13 men and 14 women, Wang et al.'s abstract), mean body mass 70.8 kg; seat pan flat (0 deg), no
  back support (NVF); hands position not stated in the table (the study measured hands in lap and hands on a
  steering wheel); vibration magnitude not stated in our source; 0.25-40 Hz (the points outside the model's
  0.5-20 Hz are not compared)
digitised_by: >-
  digitised points as printed in Liang & Chiang (2008) Table 3 (who digitised them from Wang et al.'s figures
  is not stated in our source); transcribed into the project's reference folder
  (measured/wang-rakheja-boileau-2004-am-postures.csv); copied here unchanged
confidence: >-
  points digitised from published figures, printed by a third party (Liang & Chiang), then transcribed from
  the printed table; not re-checked against Wang et al. (2004) itself
note: >-
  Compared with normal-no-backrest (no backrest; the occupant's hands are in the lap). Held out: the
  occupant's fitted springs were fitted to feature targets (Fairley & Griffin's 1-DoF f0 and damping ratio, a
  5 Hz STHT peak), never to this curve. The acceptance criteria are ours (issue 10), for the posture they name; the other postures' comparisons are informational.
# Acceptance: ours (issue 10 of the project), not the source's.
acceptance: { postures: [normal-no-backrest], mass_scaled: true, max_relative_rms_error: 0.10, max_peak_frequency_error_hz: 0.4, max_relative_peak_magnitude_error: 0.10 }
