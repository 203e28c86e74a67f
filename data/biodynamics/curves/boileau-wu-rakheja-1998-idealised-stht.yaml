# MEASURED (synthesised from published studies): the Boileau, Wu & Rakheja (1998) idealised range of the
# vertical seat-to-head transmissibility, as tabulated by Liang & Chiang (2008), Table 1 (README.md).
quantity: T_head_z
posture: [erect-no-backrest, liang-chiang-2008-no-backrest, liang-chiang-2008-no-backrest-damping-swapped]
# Not independent evidence for the published models: Liang & Chiang present their no-backrest model's fit to
# these data (models/published/README.md: "the range they fitted"), and the damping-swapped variant is the
# reading chosen because it follows these means best.
fitted: [liang-chiang-2008-no-backrest, liang-chiang-2008-no-backrest-damping-swapped]
input: seat:z
source: >-
  Boileau, Wu & Rakheja (1998) J. Sound Vib. 215(4):841-862, idealised range of the seated body's vertical
  seat-to-head transmissibility (mean, lower and upper limits), as tabulated in Liang & Chiang (2008)
  Industrial Health 46:125-137, Table 1
conditions: >-
  erect upright sitting, no backrest, feet supported and vibrated with the seat, hands in lap; body mass
  49-94 kg (no mean stated in our source); vertical vibration below 5 m/s2; 0.5-20 Hz; magnitude only
digitised_by: >-
  transcribed from Liang & Chiang (2008) Table 1 into the project's reference folder
  (measured/boileau-wu-rakheja-1998-idealised-no-backrest.csv); copied here unchanged, STHT columns only
confidence: >-
  a printed table, transcribed (no digitising); not re-checked against Boileau et al. (1998) itself
note: >-
  An idealised range synthesised by Boileau et al. from several published data sets, not one group of
  subjects: lower and upper are the limits of the range, not a standard deviation. Compared with
  erect-no-backrest (erect, no backrest, hands in lap, as the subjects sat), with Liang & Chiang's no-backrest
  model as printed and with its damping-swapped variant (models/published/README.md). Held out for
  erect-no-backrest: the occupant's springs were fitted on normal-no-backrest to a 5 Hz STHT peak of Boileau &
  Rakheja (1998), a related measurement, but never to this curve. Marked fitted for the two published
  postures (see `fitted`). The acceptance criteria are ours (issue 10), for the posture they name; the other postures' comparisons are informational.
# Acceptance: ours (issue 10 of the project), not the source's.
acceptance: { postures: [erect-no-backrest], max_rms_error: 0.10, min_within_range_fraction: 0.9 }
