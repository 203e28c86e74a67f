# Joint fit of the 14-DoF occupant (models/occupant-14dof-male.urdf) in four postures to the curve datasets
# of data/biodynamics/curves (docs/fit.md, "Joint fits"). Run:
#   seatdyn fit --spec models/fits/occupant-joint.yaml --output-dir target/fits/occupant-joint
# Paths are relative to this file. To change the parameter list (e.g. when new tissue elements land), edit
# `shared:` / `specific:`; each entry needs `bounds` and their `source` (a reference, or ASSUMED with why).
# Bounds are in SI (N/m, N s/m for couplings and prismatic joints; N m/rad, N m s/rad for revolute joints).
# The published values quoted below are those of models/tools/published.py (Liang & Chiang 2008 Tables 4
# and 5); Wei & Griffin (1998) is the occupant's start value (models/tools/occupant.py). No offline source
# gives a population range for these lumped elements, so every range is ours, set to span those values.
postures:
  - ../../postures/erect-no-backrest.yaml
  - ../../postures/normal-no-backrest.yaml
  - ../../postures/normal-backrest-vertical.yaml
  - ../../postures/normal-backrest-12.yaml
  - ../../postures/normal-backrest-20.yaml

# Set in every posture that has the path. The tissue contacts are standard-linear-solid chains
# (models/tools/occupant.py): the element's own k1, c1 and, in series, a spring ks parallel to a slip damper
# whose small-amplitude slope cs is fitted here (the linear model sees cs; the slip force and ks are set by the
# softening search afterwards, models/README.md).
shared:
  - path: couplings.ischial.normal.stiffness
    bounds: [2.0e4, 1.5e5]
    source: "ASSUMED range spanning published buttock vertical stiffness: Cho & Yoon 2001 36 kN/m (Liang & Chiang 2008 Table 4), Wei & Griffin 1998 42.9 kN/m, Liang & Chiang 2008 Table 5 kv2 151.6 kN/m"
    # The buttock under the pelvis is stiffer when the back is supported: Liang & Chiang (2008) fitted one
    # kv2 without a backrest (*2, 151625 N/m) and another with a vertical or inclined backrest (*3, 212275 N/m),
    # a ratio of 1.40 that their model needs to follow Wang et al.'s (2004) higher resonance with a backrest.
    # The bounds and the fitted value are those of the postures without a backrest.
    scale:
      factor: 1.4
      postures: [normal-backrest-vertical, normal-backrest-12, normal-backrest-20]
      source: "Liang & Chiang 2008 Table 5: kv2 with a vertical or inclined backrest (*3, 212275 N/m) over kv2 without (*2, 151625 N/m)"
  - path: couplings.ischial.normal.damping
    bounds: [200, 1.0e4]
    source: "ASSUMED range spanning Wei & Griffin 1998 721 N s/m and Liang & Chiang 2008 Table 5 cv1 8010 N s/m"
  - path: couplings.thigh.normal.stiffness
    bounds: [1.0e4, 1.5e5]
    source: "ASSUMED range spanning Liang & Chiang 2008 Table 5 kv1 16.7 kN/m and Cho & Yoon 2001 kv1 36 kN/m (Table 4)"
  - path: couplings.thigh.normal.damping
    bounds: [50, 1.0e4]
    source: "ASSUMED range spanning Wei & Griffin 1998 721 N s/m and Liang & Chiang 2008 Table 5 cv1 8010 N s/m"
  - path: [couplings.ischial.normal.series.damping, couplings.thigh.normal.series.damping]
    bounds: [2.0e3, 2.0e5]
    source: "ASSUMED: the slip damper's small-amplitude slope; from a tenth to ten times the stiffest tissue's k/omega at 5 Hz (a damper that barely sticks to one that is rigid)"
  - path: couplings.ischial.pitch.stiffness
    bounds: [20, 2000]
    source: "Winkler patch estimate k L^2/12 of the buttock contact: 20-150 kN/m over 0.1-0.4 m (models/tools/occupant.py)"
  - path: couplings.ischial.pitch.damping
    bounds: [1, 500]
    source: "ASSUMED: the pitch patch's damping, c L^2/12 with the normal damping range above over 0.1-0.4 m"
  - path: joints.visc_z.stiffness
    bounds: [5.0e3, 1.0e5]
    source: "ASSUMED range spanning the occupant's 5 kN/m start and Liang & Chiang 2008 Table 5 kv5 18.4 kN/m (viscera)"
  - path: joints.visc_z.damping
    bounds: [20, 3000]
    source: "ASSUMED (no offline source for viscera damping; Liang & Chiang's cv5 0.4 N s/m is implausible, models/published/README.md)"
  - path: joints.lumbar_axial.stiffness
    bounds: [3.0e4, 5.0e5]
    source: "ASSUMED range around Liang & Chiang 2008 Table 5 k1 72 kN/m and k3 46.3 kN/m (axial trunk springs)"
  - path: [joints.lumbar.stiffness, joints.thoracic.stiffness]
    bounds: [150, 1.0e4]
    source: "ASSUMED; lower bound above the trunk's gravity stiffness m g l ~ 100 N m/rad (occupant.py); Liang & Chiang 2008 Table 5 kR 22-915 N m/rad"
  - path: [joints.neck.stiffness, joints.head.stiffness]
    bounds: [50, 3000]
    source: "ASSUMED range spanning Liang & Chiang 2008 Table 5 kR4 915 N m/rad (C7) and the occupant's 300 N m/rad"
  - path: [couplings.lumbar_back.shear.series.damping, couplings.thoracic_back.shear.series.damping]
    bounds: [20, 2.0e4]
    source: "ASSUMED: the viscous slip interface of the back on the backrest, from creeping at every frequency to sticking above 0.5 Hz"
  - path: [couplings.lumbar_back.normal.stiffness, couplings.thoracic_back.normal.stiffness]
    bounds: [2.0e3, 1.0e5]
    source: "ASSUMED range spanning back-backrest stiffness of Liang & Chiang 2008 Table 5 kh3 17.2 kN/m, kh5 25 kN/m and Cho & Yoon 2001 kh3 20.2 kN/m"

# The cost: weight x (relative rms of |H| over the dataset's points in 0.5-20 Hz)^2, plus range x (relative rms
# of |H| outside [lower, upper])^2. AM datasets with body_mass_kg are compared with the model mass-scaled.
# Fitted: the seat-to-head transmissibility of the erect posture (Boileau et al.) and the apparent masses of the
# normal posture without a backrest, with a vertical one and with one inclined 12 deg (Wang et al., BIF added by
# issue 23), plus the static apparent mass everywhere. The static terms weigh 0.2 (ours): at weight 1 the fit
# takes the static apparent mass from +4 % to about +1 % (its acceptance is +-5 %) at the price of the
# transmissibility's in-range share (94 % -> 88 %, under the 90 % its check asks) and of the Fairley & Griffin
# 1-DoF f0 (5.8 -> 6.0 Hz); both runs are in models/README.md ("The backrest").
terms:
  - {posture: erect-no-backrest, dataset: ../../data/biodynamics/curves/boileau-wu-rakheja-1998-idealised-stht.csv, weight: 1, range: 1}
  - {posture: normal-no-backrest, dataset: ../../data/biodynamics/curves/wang-rakheja-boileau-2004-nvf-am.csv, weight: 1}
  - {posture: normal-backrest-vertical, dataset: ../../data/biodynamics/curves/wang-rakheja-boileau-2004-bvf-am.csv, weight: 1}
  - {posture: normal-backrest-12, dataset: ../../data/biodynamics/curves/wang-rakheja-boileau-2004-bif-am.csv, weight: 1}
  - {posture: erect-no-backrest, target: am_static, weight: 0.2}
  - {posture: normal-no-backrest, target: am_static, weight: 0.2}
  - {posture: normal-backrest-vertical, target: am_static, weight: 0.2}
  - {posture: normal-backrest-12, target: am_static, weight: 0.2}
  - {posture: normal-backrest-20, target: am_static, weight: 0.2}

# Evaluated before and after, never in the cost: the apparent mass of the erect posture (Boileau et al.), a
# posture whose apparent mass was never fitted, and the Fairley & Griffin 1-DoF shape.
held_out:
  - {posture: erect-no-backrest, dataset: ../../data/biodynamics/curves/boileau-wu-rakheja-1998-idealised-am.csv, range: 1}
  - {posture: normal-no-backrest, dataset: ../../data/biodynamics/curves/fairley-griffin-1989-1dof-normalised-am.csv}

starts: 4
seed: 1
max_iters: 1000
output:
  dir: ../../target/fits/occupant-joint
