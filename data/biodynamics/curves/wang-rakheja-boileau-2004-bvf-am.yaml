# MEASURED: the mean vertical seat-pan apparent mass of 27 subjects, Wang, Rakheja & Boileau (2004),
# vertical backrest (BVF), as tabulated by Liang & Chiang (2008), Table 3 (README.md).
quantity: AM_seat_pan_z
posture: [normal-backrest-vertical, liang-chiang-2008-backrest-12]
input: seat:z
body_mass_kg: 70.8
source: >-
  Wang, Rakheja & Boileau (2004) Int. J. Industrial Ergonomics 34:289-306, mean vertical seat-pan apparent
  mass (kg) of 27 subjects, vertical backrest (BVF), seat pan flat (0 deg); digitised points as tabulated in
  Liang & Chiang (2008) Industrial Health 46:125-137, Table 3
conditions: >-
  27 subjects (13 men and 14 women, Wang et al.'s abstract), mean body mass 70.8 kg; seat pan flat (0 deg),
  vertical backrest (BVF); hands position not stated in the table (the study measured hands in lap and hands
  on a steering wheel); vibration magnitude not stated in our source; 0.25-40 Hz (the points outside the
  model's 0.5-20 Hz are not compared)
digitised_by: >-
  digitised points as printed in Liang & Chiang (2008) Table 3 (who digitised them from Wang et al.'s figures
  is not stated in our source); transcribed into the project's reference folder
  (measured/wang-rakheja-boileau-2004-am-postures.csv); copied here unchanged
confidence: >-
  points digitised from published figures, printed by a third party (Liang & Chiang), then transcribed from
  the printed table; not re-checked against Wang et al. (2004) itself
fitted: [liang-chiang-2008-backrest-12]
note: >-
  Compared with normal-backrest-vertical (held out) and with Liang & Chiang's backrest model at 12 deg, which
  the paper fitted to Wang et al.'s data (so that comparison is not independent evidence). Our transcription
  names this curve "vertical backrest"; Wang et al. studied a vertical and an inclined backrest, and Liang &
  Chiang's posture for these data is at 12 deg: which backrest condition their Table 3 shows could not be
  checked against the paper here. The acceptance criteria are ours (issue 10), for the posture they name; the other postures' comparisons are informational.
# Acceptance: ours (issue 10 of the project), not the source's.
acceptance: { postures: [normal-backrest-vertical], mass_scaled: true, max_relative_rms_error: 0.10, max_peak_frequency_error_hz: 0.4, max_relative_peak_magnitude_error: 0.10 }
