# Joint fit of the 14-DoF occupant (models/occupant-14dof-male.urdf) in five postures to the curve datasets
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
  - path: couplings.ischial.normal.damping
    bounds: [50, 1.0e4]
    source: "ASSUMED range spanning Wei & Griffin 1998 721 N s/m and Liang & Chiang 2008 Table 5 cv1 8010 N s/m, down to 50 N s/m (issue 23): a nearly elastic element whose damping sits in the series arm is a standard linear solid, whose impedance stays finite at high frequency"
  - path: couplings.thigh.normal.stiffness
    bounds: [1.0e4, 1.5e5]
    source: "ASSUMED range spanning Liang & Chiang 2008 Table 5 kv1 16.7 kN/m and Cho & Yoon 2001 kv1 36 kN/m (Table 4)"
  - path: couplings.thigh.normal.damping
    bounds: [20, 1.0e4]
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
  # The back on the backrest (issue 23; models/tools/occupant.py): two contacts in parallel, each half of a
  # published whole-back contact; friction mu 0.4 (Lamsal & Bush 2024) and its slip velocity 1 mm/s (a Coulomb
  # law, ASSUMED; models/tools/occupant.py) are not fitted.
  - path: [couplings.lumbar_back.normal.stiffness, couplings.thoracic_back.normal.stiffness]
    bounds: [6.55e3, 1.365e4]
    source: "half of Cho & Yoon 2001 kh3 20.2 +/- 7.1 kN/m (mean +/- SD, Liang & Chiang 2008 Table 4) per contact; spans half of Liang & Chiang 2008 Table 5 kh3 17.2 kN/m"
  - path: [couplings.lumbar_back.shear.stiffness, couplings.thoracic_back.shear.stiffness]
    bounds: [750, 1.365e4]
    source: "ASSUMED: from half of Cho & Yoon 2001 / Liang & Chiang 2008 kv3 2.3 - 0.8 kN/m (the whole back's shear along the backrest, fitted in those models) up to the normal stiffness's upper bound above: a soft layer's shear stiffness G A / h stays below its compressive stiffness E A / h (G ~ E / 3 for nearly incompressible tissue)"

# The cost: weight x (relative rms of |H| over the dataset's points in 0.5-20 Hz)^2, plus range x (relative rms
# of |H| outside [lower, upper])^2. AM datasets with body_mass_kg are compared with the model mass-scaled.
# Fitted: the seat-to-head transmissibility of the erect posture (Boileau et al.) and the apparent masses of the
# normal posture without a backrest, with a vertical one and with one inclined 12 deg (Wang et al., NVF, BVF,
# BIF; BIF since issue 23), plus the static apparent mass everywhere.
terms:
  - {posture: erect-no-backrest, dataset: ../../data/biodynamics/curves/boileau-wu-rakheja-1998-idealised-stht.csv, weight: 1, range: 1}
  - {posture: normal-no-backrest, dataset: ../../data/biodynamics/curves/wang-rakheja-boileau-2004-nvf-am.csv, weight: 1}
  - {posture: normal-backrest-vertical, dataset: ../../data/biodynamics/curves/wang-rakheja-boileau-2004-bvf-am.csv, weight: 1}
  - {posture: normal-backrest-12, dataset: ../../data/biodynamics/curves/wang-rakheja-boileau-2004-bif-am.csv, weight: 1}
  - {posture: erect-no-backrest, target: am_static, weight: 1}
  - {posture: normal-no-backrest, target: am_static, weight: 1}
  - {posture: normal-backrest-vertical, target: am_static, weight: 1}
  - {posture: normal-backrest-12, target: am_static, weight: 1}
  - {posture: normal-backrest-20, target: am_static, weight: 1}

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
