# MEASURED: the mean vertical seat-pan apparent mass of 27 subjects, Wang, Rakheja & Boileau (2004),
# backrest inclined 12 deg from vertical (BIF), as tabulated by Liang & Chiang (2008), Table 3 (README.md).
quantity: AM_seat_pan_z
posture: [normal-backrest-12, liang-chiang-2008-backrest-12]
input: seat:z
body_mass_kg: 70.8
source: >-
  Wang, Rakheja & Boileau (2004) Int. J. Industrial Ergonomics 34:289-306, mean vertical seat-pan apparent
  mass (kg) of 27 subjects, backrest inclined 12 deg (BIF), seat pan flat (0 deg); digitised points as
  tabulated in Liang & Chiang (2008) Industrial Health 46:125-137, Table 3 (the BIF column)
conditions: >-
  27 subjects (13 men and 14 women, Wang et al.'s abstract), mean body mass 70.8 kg; seat pan flat (0 deg),
  back supported by a backrest inclined 12 deg from vertical (BIF); hands position not stated in the table
  (the study measured hands in lap and hands on a steering wheel); vibration magnitude not stated in our
  source; 0.25-40 Hz (the points outside the model's 0.5-20 Hz are not compared)
digitised_by: >-
  digitised points as printed in Liang & Chiang (2008) Table 3 (who digitised them from Wang et al.'s figures
  is not stated in our source); transcribed into the project's reference folder
  (measured/wang-rakheja-boileau-2004-am-bif-12deg.csv); copied here unchanged (frequency and magnitude columns)
confidence: >-
  points digitised from published figures, printed by a third party (Liang & Chiang), then transcribed from
  the printed table; not re-checked against Wang et al. (2004) itself
fitted: [liang-chiang-2008-backrest-12]
note: >-
  Compared with normal-backrest-12 (the occupant against a backrest inclined 12 deg, hands in lap) and with
  Liang & Chiang's backrest model at 12 deg, which the paper fitted to Wang et al.'s data (not independent
  evidence). The occupant's joint fit uses this curve since issue 23 (the posture's header names it, so
  validate marks the comparison fitted). The acceptance criteria are ours (issue 23, as for NVF and BVF), for
  the posture they name; the other postures' comparisons are informational.
# Acceptance: ours (issue 23 of the project, as issue 10's for NVF and BVF), not the source's.
acceptance: { postures: [normal-backrest-12], mass_scaled: true, max_relative_rms_error: 0.10, max_peak_frequency_error_hz: 0.4, max_relative_peak_magnitude_error: 0.10 }
