# MEASURED (synthesised from published studies): the Boileau, Wu & Rakheja (1998) idealised range of the
# vertical apparent mass at the seat, as tabulated by Liang & Chiang (2008), Table 1 (README.md).
quantity: AM_seat_pan_z
posture: [erect-no-backrest, liang-chiang-2008-no-backrest, liang-chiang-2008-no-backrest-damping-swapped]
# Not independent evidence for the published models: Liang & Chiang present their no-backrest model's fit to
# these data (models/published/README.md: "the range they fitted"), and the damping-swapped variant is the
# reading chosen because it follows these means best.
fitted: [liang-chiang-2008-no-backrest, liang-chiang-2008-no-backrest-damping-swapped]
input: seat:z
source: >-
  Boileau, Wu & Rakheja (1998) J. Sound Vib. 215(4):841-862, idealised range of the seated body's vertical
  apparent mass (mean, lower and upper limits, kg), as tabulated in Liang & Chiang (2008) Industrial
  Health 46:125-137, Table 1
conditions: >-
  erect upright sitting, no backrest, feet supported and vibrated with the seat, hands in lap; body mass
  49-94 kg (no mean stated in our source); vertical vibration below 5 m/s2; 0.5-20 Hz; magnitude only
digitised_by: >-
  transcribed from Liang & Chiang (2008) Table 1 into the project's reference folder
  (measured/boileau-wu-rakheja-1998-idealised-no-backrest.csv); copied here unchanged, apparent-mass columns
  only
confidence: >-
  a printed table, transcribed (no digitising); not re-checked against Boileau et al. (1998) itself
note: >-
  An idealised range synthesised by Boileau et al. from several published data sets, not one group of
  subjects: lower and upper are the limits of the range, not a standard deviation. No body_mass_kg: our
  source gives the range 49-94 kg and no mean, so the mass-scaled comparison is not made. Compared with
  erect-no-backrest (erect, no backrest, hands in lap; held out: no shipped occupant posture was fitted to
  this curve), with Liang & Chiang's no-backrest model as printed and with its damping-swapped variant
  (marked fitted, see `fitted`). The acceptance criteria are ours (issue 10), for the posture they name; the other postures' comparisons are informational.
# Acceptance: ours (issue 10 of the project), not the source's.
acceptance: { postures: [erect-no-backrest], max_relative_rms_error: 0.10, min_within_range_fraction: 0.9 }
