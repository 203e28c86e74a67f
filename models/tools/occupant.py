#!/usr/bin/env python3
"""Generates the seatdyn 14-DoF occupant: the URDFs in models/ and the nine automotive postures in postures/.

    python3 models/tools/occupant.py            # from the repository root; rewrites the generated files

One script writes both so that the body (masses, lengths, joint springs) is the same person in every posture
and every contact sits where the kinematics put the body. Every number comes from one of:
  * de Leva (1996) segment parameters, data/anthropometry/de_leva_1996.csv, scaled to the body YAML in
    models/bodies/ (masses by body mass, lengths by stature);
  * a named constant below marked ASSUMED, with why (geometry and parameters no offline source gives);
  * `seatdyn fit` against a named target (FITTED below, with the command in models/README.md).
Nothing is tuned by hand to pass a validation check.

The 14 degrees of freedom (sagittal plane, both sides lumped):
  pelvis x, z, pitch (root) | lumbar_axial (z compliance at omphalion, ~L3/L4) | lumbar (pitch) |
  thoracic (pitch, at the xiphoid, ~T10) | visc_x, visc_z (abdominal viscera on springs) | neck (C7/T1 pitch) |
  head (C0/C1 pitch) | hip | knee | shoulder | elbow.
The pregnant variant adds uterus_x and uterus_z (16 DoF).
"""
import csv
import math
import os
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from build_example import combine  # noqa: E402  (parallel-axis sum of segments, shared with the example body)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# --- Geometry no table gives (ASSUMED, scaled with stature) -----------------------------------------------------
ISCHIAL_BELOW_HIP = 0.09    # ASSUMED m: ischial tuberosities below the hip joint centres (seated, uncompressed)
THIGH_CONTACT_FRAC = 0.55   # ASSUMED: thigh-seat contact centre along the thigh, hip to knee
THIGH_HALF_DEPTH = 0.09     # ASSUMED m: thigh underside below the thigh axis (equal to the ischial depth, so
                            #   horizontal thighs touch the flat seat pan)
THIGH_TOP = 0.07            # ASSUMED m: thigh top surface above the axis (where the hands rest in the lap)
LAP_FRAC = 0.65             # ASSUMED: where the hands rest along the thigh
BACK_DEPTH = 0.11           # ASSUMED m: back surface behind de Leva's trunk axis (suprasternale-mid-hip line)
NECK_LENGTH = 0.10          # ASSUMED m: C7/T1 to the head pivot (C0/C1, taken at mid-gonion height)
HEEL_TO_ANKLE = 0.25        # ASSUMED fraction of foot length from the heel to below the lateral malleolus
ANKLE_HEIGHT = 0.08         # ASSUMED m: lateral malleolus above the sole
VISCERA_SHARE = 0.5         # ASSUMED: share of de Leva's middle trunk (xiphoid-omphalion) mass that is abdominal
                            #   viscera free to move on springs (of the order used by lumped seated models)
VISCERA_FORWARD = 0.03      # ASSUMED m: viscera centre ahead of the trunk axis
CARRIER_MASS = 0.05         # kg: the schema needs mass > 0 on every moving link; carriers (lumbar_carrier,
                            #   viscera_carrier, neck, uterus_carrier) are intermediate frames between two joints,
                            #   this small mass moves with the segment they carry and changes no result noticeably
CARRIER_IYY = 1.0e-5

# Pregnancy (third trimester, 40 weeks): uterus and its contents, from the table of the components of weight gain of
# Hytten & Leitch (1971) The Physiology of Human Pregnancy, 2nd ed., Blackwell (as reproduced in obstetrics
# textbooks): fetus 3.40 kg, placenta 0.65 kg, amniotic fluid 0.80 kg, uterus 0.97 kg. Quoted from that widely
# reproduced table; not re-checked against the book offline. The rest of the gestational gain (blood, fluid, fat,
# breasts) is not modelled.
UTERUS_MASS = 3.40 + 0.65 + 0.80 + 0.97
UTERUS_RADIUS = 0.13        # ASSUMED m: radius of gyration of the uterus (a sphere of about 0.2 m diameter)
UTERUS_POS = (0.13, 0.10)   # ASSUMED m: uterus centre ahead of and above the hip joint centre, pelvis frame


def body(path):
    spec = yaml.safe_load(open(os.path.join(ROOT, path)))
    rows = {r["segment"]: r for r in csv.DictReader(open(os.path.join(ROOT, "data/anthropometry/de_leva_1996.csv")))
            if r["sex"] == spec["sex"]}
    sample = {"male": (73.0, 1.741), "female": (61.9, 1.735)}[spec["sex"]]  # de Leva's sample means
    s_m, s_l = spec["mass_kg"] / 100.0, spec["stature_m"] / sample[1]
    seg = {}
    for name, r in rows.items():
        length = float(r["length_mm"]) / 1000.0 * s_l
        mass = float(r["mass_pct"]) * s_m
        rg = float(r["r_sagittal_pct"]) / 100.0 * length
        seg[name] = dict(m=mass, L=length, c=float(r["com_pct_from_proximal"]) / 100.0 * length, i=mass * rg * rg)
    return spec, seg, s_l


SKIN, CLOTH, DARK, ORGAN = "0.85 0.65 0.55 1", "0.35 0.45 0.75 1", "0.25 0.25 0.30 1", "0.75 0.35 0.35 1"


def box(x, z, sx, sy, sz, rgba, pitch=0.0):
    return (f'    <visual><origin xyz="{x:.4f} 0 {z:.4f}" rpy="0 {pitch:.4f} 0"/><geometry><box size="{sx:.3f} {sy:.3f} {sz:.3f}"/>'
            f'</geometry><material name="m"><color rgba="{rgba}"/></material></visual>')


def sphere(x, z, r, rgba):
    return (f'    <visual><origin xyz="{x:.4f} 0 {z:.4f}"/><geometry><sphere radius="{r:.3f}"/></geometry>'
            f'<material name="m"><color rgba="{rgba}"/></material></visual>')


def link(name, mass, com, iyy, note, visual=""):
    return f"""  <!-- {note} -->
  <link name="{name}">
    <inertial><origin xyz="{com[0]:.5f} 0 {com[1]:.5f}"/><mass value="{mass:.4f}"/>
      <inertia ixx="{iyy:.6f}" iyy="{iyy:.6f}" izz="{iyy:.6f}" ixy="0" ixz="0" iyz="0"/></inertial>
{visual}
  </link>"""


def joint(name, kind, parent, child, xyz, note, axis="0 1 0"):
    ax = "" if kind == "fixed" else f'<axis xyz="{axis}"/>'
    lim = "" if kind == "fixed" else '<limit lower="-3" upper="3" effort="1e4" velocity="10"/>'
    return f"""  <!-- {note} -->
  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
    <origin xyz="{xyz[0]:.5f} 0 {xyz[1]:.5f}"/>{ax}{lim}</joint>"""


def geometry(seg, s_l):
    """Joint positions and contact points in link frames (m), shared by the URDF and the postures."""
    g = {}
    g["lumbar"] = (0.0, seg["lower_trunk"]["L"])                  # omphalion, pelvis frame
    g["thoracic"] = (0.0, seg["middle_trunk"]["L"])               # xiphoid, abdomen frame
    g["neck"] = (0.0, seg["upper_trunk"]["L"])                    # suprasternale (C7/T1), thorax frame
    g["head"] = (0.0, NECK_LENGTH * s_l)                          # head pivot, neck frame
    g["shoulder"] = (0.0, seg["upper_trunk"]["L"])                # ASSUMED at suprasternale height, thorax frame
    g["knee"] = (seg["thigh"]["L"], 0.0)
    g["elbow"] = (0.0, -seg["upper_arm"]["L"])
    g["ankle"] = (0.0, -seg["shank"]["L"])
    g["viscera"] = (VISCERA_FORWARD * s_l, seg["middle_trunk"]["L"] - seg["middle_trunk"]["c"])
    g["ischial"] = (0.0, -ISCHIAL_BELOW_HIP * s_l)
    g["thigh_contact"] = (THIGH_CONTACT_FRAC * seg["thigh"]["L"], -THIGH_HALF_DEPTH * s_l)
    g["lap"] = (LAP_FRAC * seg["thigh"]["L"], THIGH_TOP * s_l)
    g["hand"] = (0.0, -seg["forearm"]["L"] - seg["hand"]["c"])    # hand centre, forearm frame
    g["lumbar_back"] = (-BACK_DEPTH * s_l, 0.5 * seg["middle_trunk"]["L"])
    g["thoracic_back"] = (-BACK_DEPTH * s_l, 0.5 * seg["upper_trunk"]["L"])
    ft = seg["foot"]
    g["sole"] = ((ft["c"] / ft["L"] - HEEL_TO_ANKLE) * ft["L"], -ANKLE_HEIGHT * s_l)   # feet frame
    g["head_com"] = (0.0, seg["head_neck"]["L"] - seg["head_neck"]["c"])
    return g


def urdf(body_path, name, pregnant=False):
    spec, seg, s_l = body(body_path)
    g = geometry(seg, s_l)
    lt, mt, ut, hn = seg["lower_trunk"], seg["middle_trunk"], seg["upper_trunk"], seg["head_neck"]
    th, sh, ft, ua, fa, ha = (seg[k] for k in ("thigh", "shank", "foot", "upper_arm", "forearm", "hand"))
    src = f"de Leva 1996 table 4 ({spec['sex']}), scaled to {spec['mass_kg']} kg, {spec['stature_m']} m"
    out = ['<?xml version="1.0"?>',
           f"<!-- GENERATED by models/tools/occupant.py from {body_path} and data/anthropometry/de_leva_1996.csv.",
           f"     {src}. Do not edit by hand: edit the script or the body file and rerun it. -->",
           f'<robot name="{name}">']
    out.append(link("pelvis", lt["m"], (0.0, lt["L"] - lt["c"]), lt["i"],
                    f"lower trunk (omphalion to mid-hip) {lt['m']:.3f} kg, {src}; frame at the hip joint centres",
                    box(-0.02, 0.35 * lt["L"], 0.22, 0.34, lt["L"] + ISCHIAL_BELOW_HIP * s_l, CLOTH)))
    out.append(joint("lumbar_axial", "prismatic", "pelvis", "lumbar_carrier", g["lumbar"],
                     "axial (z) compliance of the lumbar spine and trunk tissue at omphalion", axis="0 0 1"))
    out.append(link("lumbar_carrier", CARRIER_MASS, (0.0, 0.0), CARRIER_IYY, "carrier frame between lumbar_axial and lumbar"))
    mv = VISCERA_SHARE * mt["m"]
    mt_com = (0.0, mt["L"] - mt["c"])
    out.append(link("abdomen", mt["m"] - mv, mt_com, (1 - VISCERA_SHARE) * mt["i"],
                    f"middle trunk (xiphoid to omphalion) less the viscera: {mt['m']:.3f} - {mv:.3f} kg",
                    box(0.0, mt["L"] / 2, 0.22, 0.34, mt["L"], CLOTH)))
    out.append(joint("lumbar", "revolute", "lumbar_carrier", "abdomen", (0.0, 0.0), "lumbar pitch (omphalion, ~L3/L4)"))
    out.append(joint("visc_x", "prismatic", "abdomen", "viscera_carrier", g["viscera"], "viscera fore-aft", axis="1 0 0"))
    out.append(link("viscera_carrier", CARRIER_MASS, (0.0, 0.0), CARRIER_IYY, "carrier frame between visc_x and visc_z"))
    out.append(joint("visc_z", "prismatic", "viscera_carrier", "viscera", (0.0, 0.0), "viscera vertical", axis="0 0 1"))
    out.append(link("viscera", mv, (0.0, 0.0), VISCERA_SHARE * mt["i"],
                    f"abdominal viscera: {VISCERA_SHARE} of the middle trunk mass (ASSUMED share) and of its inertia",
                    sphere(0.0, 0.0, 0.07, ORGAN)))
    out.append(joint("thoracic", "revolute", "abdomen", "thorax", g["thoracic"], "thoracic pitch (xiphoid, ~T10)"))
    out.append(link("thorax", ut["m"], (0.0, ut["L"] - ut["c"]), ut["i"],
                    f"upper trunk (suprasternale to xiphoid) {ut['m']:.3f} kg",
                    box(0.0, ut["L"] / 2, 0.24, 0.38, ut["L"], CLOTH)))
    out.append(joint("neck", "revolute", "thorax", "neck", g["neck"], "neck pitch (C7/T1)"))
    out.append(link("neck", CARRIER_MASS, (0.0, g["head"][1] / 2), CARRIER_IYY,
                    "neck: a carrier; de Leva gives head and neck as one segment, its mass is in `head`",
                    box(0.0, g["head"][1] / 2, 0.10, 0.10, g["head"][1], SKIN)))
    out.append(joint("head", "revolute", "neck", "head", g["head"], "head pitch (C0/C1, at mid-gonion height)"))
    out.append(link("head", hn["m"], g["head_com"], hn["i"],
                    f"head + neck {hn['m']:.3f} kg; COM {g['head_com'][1]:.4f} m above mid-gonion",
                    sphere(0.02, g["head_com"][1], 0.10 * s_l, SKIN)))
    out.append(joint("shoulder", "revolute", "thorax", "upper_arms", g["shoulder"], "shoulder flexion (both arms)"))
    out.append(link("upper_arms", 2 * ua["m"], (0.0, -ua["c"]), 2 * ua["i"], f"both upper arms 2 x {ua['m']:.3f} kg",
                    box(0.0, -ua["L"] / 2, 0.09, 0.46, ua["L"], CLOTH)))
    fh = combine([(2 * fa["m"], (0.0, -fa["c"]), 2 * fa["i"]), (2 * ha["m"], (0.0, -fa["L"] - ha["c"]), 2 * ha["i"])])
    out.append(joint("elbow", "revolute", "upper_arms", "forearms", g["elbow"], "elbow flexion (both arms)"))
    out.append(link("forearms", fh[0], fh[1], fh[2], f"both forearms and hands 2 x ({fa['m']:.3f} + {ha['m']:.3f}) kg",
                    box(0.0, -(fa["L"] + ha["L"]) / 2, 0.07, 0.46, fa["L"] + ha["L"], SKIN)))
    out.append(joint("hip", "revolute", "pelvis", "thighs", (0.0, 0.0), "hip flexion (both thighs)"))
    out.append(link("thighs", 2 * th["m"], (th["c"], 0.0), 2 * th["i"], f"both thighs 2 x {th['m']:.3f} kg",
                    box(th["L"] / 2, 0.0, th["L"], 0.36, 2 * THIGH_HALF_DEPTH * s_l * 0.9, DARK)))
    out.append(joint("knee", "revolute", "thighs", "shanks", g["knee"], "knee flexion"))
    out.append(link("shanks", 2 * sh["m"], (0.0, -sh["c"]), 2 * sh["i"], f"both shanks 2 x {sh['m']:.3f} kg",
                    box(0.0, -sh["L"] / 2, 0.10, 0.30, sh["L"], DARK)))
    foot_com = ((ft["c"] / ft["L"] - HEEL_TO_ANKLE) * ft["L"], -ANKLE_HEIGHT * s_l / 2)
    out.append(joint("ankles", "fixed", "shanks", "feet", g["ankle"], "feet rigid with the shanks"))
    out.append(link("feet", 2 * ft["m"], foot_com, 2 * ft["i"], f"both feet 2 x {ft['m']:.3f} kg",
                    box(ft["L"] * (0.5 - HEEL_TO_ANKLE), -ANKLE_HEIGHT * s_l / 2, ft["L"], 0.30, ANKLE_HEIGHT * s_l, "0.15 0.15 0.15 1")))
    if pregnant:
        out.append(joint("uterus_x", "prismatic", "pelvis", "uterus_carrier", UTERUS_POS, "uterus fore-aft", axis="1 0 0"))
        out.append(link("uterus_carrier", CARRIER_MASS, (0.0, 0.0), CARRIER_IYY, "carrier frame between uterus_x and uterus_z"))
        out.append(joint("uterus_z", "prismatic", "uterus_carrier", "uterus", (0.0, 0.0), "uterus vertical", axis="0 0 1"))
        out.append(link("uterus", UTERUS_MASS, (0.0, 0.0), UTERUS_MASS * UTERUS_RADIUS ** 2,
                        f"uterus and contents at 40 weeks {UTERUS_MASS:.2f} kg (Hytten & Leitch 1971, see the script)",
                        sphere(0.0, 0.0, 0.13, ORGAN)))
    out.append("</robot>")
    return "\n".join(out) + "\n", seg, g, s_l


# --- Springs and dampers ----------------------------------------------------------------------------------------
# The same person in every posture: joint springs are body properties; contact springs belong to the seat and the
# body tissue under it. Each entry: (stiffness, damping, provenance). Units: revolute N·m/rad and N·m·s/rad,
# prismatic and couplings N/m and N·s/m. "ASSUMED" means no offline source gives it and no target constrains it;
# "FITTED" names the `seatdyn fit` run (models/README.md) that set it.
FIT = ("FITTED by `seatdyn fit` against am_normalised_1dof (Fairley & Griffin 1989: 1-DoF f0 5 Hz, zeta 0.475) "
       "and stht_peak_hz=5 (Boileau & Rakheja 1998) on normal-no-backrest, all other values as below "
       "(command in models/README.md)")
def fitted_values(path):
    """The joint fit's result, `seatdyn fit --spec models/fits/occupant-joint.yaml`'s fit-parameters.csv copied to
    models/fits/occupant-joint.fitted.csv: {paths (;-joined when tied): fitted value}."""
    with open(os.path.join(ROOT, path)) as f:
        return {r["paths"]: float(r["fitted"]) for r in csv.DictReader(f)}


F = fitted_values("models/fits/occupant-joint.fitted.csv")
JOINT_FIT = ("FITTED jointly by `seatdyn fit --spec models/fits/occupant-joint.yaml` (bounds and their sources "
             "in that file; the values in models/fits/occupant-joint.fitted.csv, refitted for issue 23 with the "
             "softening search's values, the feet's law and the backrest's buttock ratio in place; models/README.md)")
JOINTS = {
    "lumbar_axial": (F["joints.lumbar_axial.stiffness"], 1.2e3, "stiffness " + JOINT_FIT + "; damping ASSUMED"),
    "lumbar":       (F["joints.lumbar.stiffness;joints.thoracic.stiffness"], 40.0, "stiffness " + JOINT_FIT + " (tied to thoracic; above the trunk's gravity stiffness m g l ~ 100 N m/rad); damping ASSUMED"),
    "thoracic":     (F["joints.lumbar.stiffness;joints.thoracic.stiffness"], 40.0, "stiffness " + JOINT_FIT + " (tied to lumbar); damping ASSUMED"),
    "visc_x":       (5.0e3, 1.0e2, "ASSUMED (fore-aft suspension of the viscera, about 5 Hz)"),
    "visc_z":       (F["joints.visc_z.stiffness"], F["joints.visc_z.damping"], JOINT_FIT),
    "neck":         (F["joints.neck.stiffness;joints.head.stiffness"], 8.0, "stiffness " + JOINT_FIT + " (tied to head); damping ASSUMED"),
    "head":         (F["joints.neck.stiffness;joints.head.stiffness"], 8.0, "stiffness " + JOINT_FIT + " (tied to neck); damping ASSUMED"),
    "hip":          (5.0e2, 20.0, "ASSUMED (passive hip; the thighs also rest on the seat)"),
    "knee":         (5.0e2, 20.0, "ASSUMED (passive knee; the feet also rest on the floor)"),
    "shoulder":     (5.0e1, 2.0, "ASSUMED (relaxed shoulder; the hands rest in the lap or on the wheel)"),
    "elbow":        (5.0e1, 2.0, "ASSUMED (relaxed elbow)"),
    "uterus_x":     (None, None, "ASSUMED: same natural frequency and damping ratio as the viscera on visc_x (k, c scaled by mass)"),
    "uterus_z":     (None, None, "ASSUMED: same natural frequency and damping ratio as the viscera on visc_z (k, c scaled by mass)"),
}
# Contacts: normal, shear (stiffness, damping) and provenance.
CONTACTS = {
    "ischial": ((F["couplings.ischial.normal.stiffness"], F["couplings.ischial.normal.damping"]), (2.0e4, 400.0),
                "normal k1, c1: " + JOINT_FIT + " (first start: Wei & Griffin (1998) J Sound Vib 212:855, "
                "42.9 kN/m, 721 N s/m); shear ASSUMED"),
    "thigh": ((F["couplings.thigh.normal.stiffness"], F["couplings.thigh.normal.damping"]), (1.0e4, 200.0), "normal k1, c1: " + JOINT_FIT + "; shear ASSUMED"),
    "feet": ((1.0e5, 1.0e3), (5.0e4, 5.0e2), "ASSUMED (upper end of the soft-tissue range; _K1_FEET below)"),
    "lumbar_back": ((F["couplings.lumbar_back.normal.stiffness;couplings.thoracic_back.normal.stiffness"], 4.0e2), (5.0e3, 1.0e2),
                    "normal stiffness " + JOINT_FIT + " (tied to thoracic_back); damping and shear ASSUMED"),
    "thoracic_back": ((F["couplings.lumbar_back.normal.stiffness;couplings.thoracic_back.normal.stiffness"], 4.0e2), (5.0e3, 1.0e2), "as lumbar_back (tied)"),
    "hands_lap": ((5.0e3, 5.0e1), (2.0e3, 2.0e1), "ASSUMED (hands resting on the thighs)"),
    "hands_wheel": ((2.0e4, 2.0e2), (2.0e4, 2.0e2), "ASSUMED (a light grip on the wheel rim)"),
}

# The buttock under the pelvis is stiffer when the back is supported: Liang & Chiang (2008) Table 5 gives kv2
# without a backrest (*2, 151625 N/m) and with a vertical or inclined backrest (*3, 212275 N/m). The same ratio
# multiplies the fitted ischial k1 in every posture with a backrest (`scale` in models/fits/occupant-joint.yaml).
def fitted_scale(path, param):
    """The factor of `param`'s `scale` in the fit's result (its `scale` column, `x1.4 in a;b`), so that the
    postures the fit did not see take the ratio the fit used."""
    with open(os.path.join(ROOT, path)) as f:
        row = next(r for r in csv.DictReader(f) if r["paths"] == param)
    return float(row["scale"].split()[0].lstrip("x"))


BACK_SEAT_RATIO = fitted_scale("models/fits/occupant-joint.fitted.csv", "couplings.ischial.normal.stiffness")
assert BACK_SEAT_RATIO == 212275.0 / 151625.0, "the spec's scale is no longer Liang & Chiang's kv2 ratio"
BACK_SEAT_NOTE = ("normal k1 here x1.4, the backrest's: Liang & Chiang 2008 Table 5 kv2 with a vertical or inclined "
                  "backrest (*3, 212275 N/m) over kv2 without (*2, 151625 N/m), the `scale` of models/fits/occupant-joint.yaml")
SOFT_KS = float(os.environ.get("SEATDYN_SOFT_KS", "2.0e4"))   # set by the softening search (models/README.md)
SOFT_F = float(os.environ.get("SEATDYN_SOFT_F", "110"))
BACK_SLIP = F["couplings.lumbar_back.shear.series.damping;couplings.thoracic_back.shear.series.damping"]
# The contacts' laws beyond a linear spring-damper (posture YAML `series`, `pitch`): each names what it models.
#  * ischial, thigh: buttock and thigh tissue as a standard-linear-solid chain, the element itself (k1, c1) in
#    series with a spring ks parallel to a slip damper (c_s, slip force F: f = F tanh(c_s v / F)). At small
#    amplitude the slip damper sticks, the chain is k1 (and the linear model is this limit); once its force
#    reaches F it slips and the chain softens towards k1 ks / (k1 + ks): the softening of the seated resonance
#    with magnitude (Fairley & Griffin 1989: about 6 Hz at 0.25 m/s2 to 4 Hz at 2.0 m/s2). Statically ks
#    carries the load (the slip damper carries none).
#  * ischial pitch: the buttock pressure distribution resists pelvis rotation (a Winkler patch of length L and
#    total stiffness k gives k L^2 / 12: 20-150 kN/m over 0.1-0.4 m gives about 20-2000 N m/rad).
#  * backrest shear: back tissue (the element) in series with a viscous slip interface (stiffness 0): it
#    sticks at the body's resonances and creeps under a steady load, so it carries no static share of the
#    weight, as a friction contact on a vertical backrest does (Wang et al. 2004: 57.5 kg at 0.25 Hz with a
#    vertical backrest against 56.4 kg without), and passes little force at 0.5 Hz.
SLS_NOTE = ("normal: standard-linear-solid chain with a slip damper in `series` (see models/tools/occupant.py); "
            "series damping (the slip damper's small-amplitude slope) " + "FITTED jointly (models/fits/occupant-joint.yaml); "
            "series stiffness and slip_force FITTED by the softening search against Fairley & Griffin (1989) "
            "(models/README.md)")
SLIP = (SOFT_KS, F["couplings.ischial.normal.series.damping;couplings.thigh.normal.series.damping"], SOFT_F)
# The soles' tissue follows the buttock's law, scaled to the feet's stiffness: the same ratio ks/k1 and time
# constant cs/ks, the slip force in proportion to k1. Without it the chains under the buttocks relax and the
# feet do not, so the weight is shared between seat and feet one way statically and another at 0.5 Hz, and the
# 0.5 Hz apparent mass exceeds the static seat-pan load by 10 % (measured; models/README.md).
_K1_ISCHIAL, _K1_FEET = F["couplings.ischial.normal.stiffness"], 1.0e5
FEET_SLIP = (SLIP[0] * _K1_FEET / _K1_ISCHIAL, SLIP[1] * _K1_FEET / _K1_ISCHIAL, SLIP[2] * _K1_FEET / _K1_ISCHIAL)
FEET_NOTE = ("normal: the buttock's standard-linear-solid law scaled to the feet (ks/k1, cs/ks as the ischial "
             "contact's, slip force in proportion to k1; ASSUMED, see models/tools/occupant.py)")
CONTACT_LAWS = {
    "ischial": dict(normal_series=SLIP, pitch=(F["couplings.ischial.pitch.stiffness"], F["couplings.ischial.pitch.damping"]),
                    notes=[SLS_NOTE, "pitch: buttock pressure distribution (Winkler patch k L^2/12), " + JOINT_FIT]),
    "thigh": dict(normal_series=SLIP, notes=[SLS_NOTE]),
    "lumbar_back": dict(shear_series=(0.0, BACK_SLIP, None),
                        notes=["shear: back tissue in series with a viscous slip interface (no static share); its damping "
                               + JOINT_FIT + " (at the lower bound: the fit wants no vertical force through a vertical backrest)"]),
    "thoracic_back": dict(shear_series=(0.0, BACK_SLIP, None),
                          notes=["shear: as lumbar_back (tied)"]),
    "feet": dict(normal_series=FEET_SLIP, notes=[FEET_NOTE]),
}


# The car seat of Cho & Yoon (2001), as tabulated by Liang & Chiang (2008) Table 4 (seat and back cushion):
# in `normal-backrest-21-car-seat` the cushion takes the `series` place of each contact, so the seat input moves
# the seat frame under the cushion. A component carries one series element, so there the tissue is its
# small-amplitude (linear) limit, k1 and c1 alone; along the backrest the slip interface stays, so the back
# cushion acts normal to the backrest only. C1/C2 of Cho & Yoon sit under the ischia and the
# thighs, as ours; their single back contact C3 is split evenly over our two back contacts (half of each value,
# the two in parallel adding up to the table's).
CY = "Liang & Chiang 2008 Table 4 (Cho & Yoon 2001)"
CAR_SEAT = {
    "ischial": dict(normal_series=(36150.0, 178.5, None), shear_series=(110650.0, 308.0, None),
                    notes=[f"car seat: seat cushion in series, {CY} rows ksv1, csv1 (normal) and ksh1, csh1 (shear)"]),
    "thigh": dict(normal_series=(36150.0, 178.5, None), shear_series=(110650.0, 308.0, None),
                  notes=[f"car seat: seat cushion in series, {CY} rows ksv2, csv2 (normal) and ksh2, csh2 (shear)"]),
    "lumbar_back": dict(normal_series=(213200.0 / 2, 672.0 / 2, None), shear_series=(0.0, BACK_SLIP, None),
                        notes=[f"car seat: back cushion in series normal to the backrest, half of {CY} rows ksh3, csh3 "
                               "(read as models/published/README.md does); along the backrest the slip interface stays "
                               "(one series element per component), so ksv3, csv3 are not used"]),
    "thoracic_back": dict(normal_series=(213200.0 / 2, 672.0 / 2, None), shear_series=(0.0, BACK_SLIP, None),
                          notes=[f"car seat: the other half of {CY} rows ksh3, csh3, as lumbar_back"]),
    # The soles take their linear limit too, like the buttock and thigh tissue above: a relaxing chain under the
    # feet alone would share the weight between seat and feet one way statically and another at 0.5 Hz.
    "feet": dict(notes=["car seat: the soles' tissue at its small-amplitude (linear) limit, as the seat contacts'"]),
}


def series_text(series):
    if series is None:
        return ""
    k, c, f = series
    slip = "" if f is None else f", slip_force: {fmt(f)}"
    return f", series: {{ stiffness: {fmt(k)}, damping: {fmt(c)}{slip} }}"


# --- Postures ---------------------------------------------------------------------------------------------------
# Segment orientations in the seat frame, degrees, positive = pitched forward (trunk segments from vertical, thighs
# from horizontal, shanks from vertical). The no-backrest postures follow the qualitative descriptions of
# Kitazaki & Griffin (1998) J Biomech 31:143-149 (erect: pelvis rotated forward, lumbar lordosis; slouched: pelvis
# rotated back, kyphotic trunk, head forward); the angles that realise them are ASSUMED. With a backrest the
# trunk lies on it (abdomen and thorax at the recline angle) and the pelvis follows half of the recline
# (ASSUMED); the head is kept upright (gaze horizontal, ASSUMED). Thighs horizontal on the flat laboratory seat,
# shanks vertical to a footrest (knee 90 deg), as in the laboratory studies the targets come from.
# Driving: upper arms 50 deg forward of the trunk and elbows flexed 25 deg (included angle 155 deg), ASSUMED values
# inside the preferred ranges reviewed by Schmidt et al. (2014) Applied Ergonomics 45:247-260 (ranges not
# re-checked offline); the wheel rim is placed where the hands are.
def trunk(recline, pelvis_extra=-5.0):
    return dict(pelvis=pelvis_extra - 0.5 * recline, abdomen=-recline, thorax=-recline, head=0.0)


POSTURES = {
    "erect-no-backrest": dict(angles=dict(pelvis=5.0, abdomen=-5.0, thorax=0.0, head=0.0), backrest=None,
                              desc="Erect upright trunk (pelvis forward, lumbar lordosis), no backrest, hands in lap"),
    "normal-no-backrest": dict(angles=dict(pelvis=-5.0, abdomen=0.0, thorax=5.0, head=0.0), backrest=None,
                               desc="Normal (comfortable) upright trunk, no backrest, hands in lap"),
    "slouched-no-backrest": dict(angles=dict(pelvis=-20.0, abdomen=5.0, thorax=20.0, head=5.0), backrest=None,
                                 desc="Slouched trunk (pelvis back, kyphotic, head forward), no backrest, hands in lap"),
    "normal-backrest-vertical": dict(angles=trunk(0.0), backrest=0.0,
                                     desc="Normal upright trunk against a vertical backrest, hands in lap"),
    "normal-backrest-12": dict(angles=trunk(12.0), backrest=12.0,
                               desc="Normal trunk against a backrest inclined 12 deg from vertical (the inclined backrest "
                                    "of Wang et al. 2004), flat rigid seat pan, hands in lap"),
    "normal-backrest-21-car-seat": dict(angles=trunk(21.0), backrest=21.0, car_seat=True,
                                        desc="Normal trunk on the car seat of Cho & Yoon (2001), backrest 21 deg from vertical, "
                                             "their seat and back cushions (Table 4 of Liang & Chiang 2008) in series with "
                                             "the tissue, seat pan flat (ASSUMED), hands in lap"),
    "normal-backrest-10": dict(angles=trunk(10.0), backrest=10.0,
                               desc="Normal trunk against a backrest reclined 10 deg from vertical, hands in lap"),
    "normal-backrest-20": dict(angles=trunk(20.0), backrest=20.0,
                               desc="Normal trunk against a backrest reclined 20 deg from vertical, hands in lap"),
    "normal-backrest-30": dict(angles=trunk(30.0), backrest=30.0,
                               desc="Normal trunk against a backrest reclined 30 deg from vertical, hands in lap"),
    "driving-hands-wheel": dict(angles=trunk(20.0), backrest=20.0, wheel=True,
                                desc="As normal-backrest-20 with the hands on a steering wheel"),
    "female-normal-no-backrest": dict(angles=dict(pelvis=-5.0, abdomen=0.0, thorax=5.0, head=0.0), backrest=None,
                                      female=True,
                                      desc="As normal-no-backrest, de Leva female body (springs as the male's, ASSUMED)"),
    "pregnant-backrest-20": dict(angles=trunk(20.0), backrest=20.0, pregnant=True,
                                 desc="Pregnant occupant (40 weeks) as normal-backrest-20, hands in lap"),
}
SHOULDER_FLEXION_DRIVING = 50.0   # deg forward of the trunk line (see above)
ELBOW_FLEXION_DRIVING = 25.0      # deg (included angle 155): hands 0.43 m above and 0.42 m ahead of the hip
                                  #   joint, 7 cm below the shoulder, forearms about level
WHEEL_NORMAL_PITCH = -65.0        # ASSUMED deg: wheel-rim frame z axis towards the driver, rim plane 25 deg from vertical


def rot(phi, v):
    c, s = math.cos(math.radians(phi)), math.sin(math.radians(phi))
    return (c * v[0] + s * v[1], -s * v[0] + c * v[1])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1])


def hang(phi, length):
    """End of a segment of `length` along its frame's -z, pitched phi."""
    return rot(phi, (0.0, -length))


def arms_to(shoulder, target, a, b, elbow_back):
    """Upper-arm and forearm angles (segments along -z) that put the hand point at `target`."""
    d = (target[0] - shoulder[0], target[1] - shoulder[1])
    r = math.hypot(*d)
    if r >= a + b:
        raise SystemExit(f"the hands cannot reach {target} (reach {a + b:.3f} m, distance {r:.3f} m)")
    phi_d = math.degrees(math.atan2(-d[0], -d[1]))
    alpha = math.degrees(math.acos((a * a + r * r - b * b) / (2 * a * r)))
    best = None
    for phi_ua in (phi_d + alpha, phi_d - alpha):
        elbow = add(shoulder, hang(phi_ua, a))
        key = elbow[0] if elbow_back else elbow[1]
        if best is None or key < best[0]:
            e = (target[0] - elbow[0], target[1] - elbow[1])
            best = (key, phi_ua, math.degrees(math.atan2(-e[0], -e[1])))
    return best[1], best[2]


def thigh_on_seat(root, g):
    """Thigh pitch (deg) that puts the thigh contact point on the seat surface z = 0 (bisection)."""
    lo, hi = -20.0, 20.0
    z = lambda phi: add(root, rot(phi, g["thigh_contact"]))[1]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        # Positive pitch lowers the contact point (it lies ahead of the hip).
        if z(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def lap_point(root, thigh_phi, g, shoulder, reach):
    """Where the hands rest on the thighs: at LAP_FRAC along the thigh, or nearer the hip when a reclined trunk
    puts the shoulders too far back (the arms then keep a bent elbow, at 92 % of their reach)."""
    lap = g["lap"]
    for i in range(101):
        x = lap[0] * (1.0 - 0.01 * i)
        p = add(root, rot(thigh_phi, (x, lap[1])))
        if math.hypot(p[0] - shoulder[0], p[1] - shoulder[1]) <= reach:
            return p
    raise SystemExit("the hands cannot reach the lap")


def fmt(v):
    return f"{v:.6g}" if abs(v) >= 1e-4 or v == 0 else f"{v:.3e}"


def spring_line(name, k, c, note, width=14):
    return f"  {name + ':':<{width}} {{ stiffness: {fmt(k)}, damping: {fmt(c)} }}   # {note}"


def posture(name, p, seg, g, s_l, urdf_rel, viscera_mass):
    a = p["angles"]
    neck_phi = 0.5 * (a["thorax"] + a["head"])
    root = rot(a["pelvis"], g["ischial"])
    root = (-root[0], -root[1])   # the ischial point sits on the seat-pan origin
    thorax_o = add(add(root, rot(a["pelvis"], g["lumbar"])), rot(a["abdomen"], g["thoracic"]))
    shoulder_w = add(thorax_o, rot(a["thorax"], g["shoulder"]))
    # Thighs as near horizontal as the pelvis allows: pitched so that the thigh contact touches the flat
    # seat pan (a pelvis rotated back lowers the hip joint, and horizontal thighs would sink into the seat).
    thigh_phi, shank_phi = thigh_on_seat(root, g), 0.0
    knee_w = add(root, rot(thigh_phi, g["knee"]))
    sole_w = add(add(knee_w, rot(shank_phi, g["ankle"])), rot(shank_phi, g["sole"]))
    ua_len, hand_len = seg["upper_arm"]["L"], -g["hand"][1]
    if p.get("wheel"):
        phi_ua = a["thorax"] - SHOULDER_FLEXION_DRIVING
        phi_fa = phi_ua - ELBOW_FLEXION_DRIVING
        hand_w = add(add(shoulder_w, hang(phi_ua, ua_len)), hang(phi_fa, hand_len))
    else:
        hand_w = lap_point(root, thigh_phi, g, shoulder_w, 0.92 * (ua_len + hand_len))
        phi_ua, phi_fa = arms_to(shoulder_w, hand_w, ua_len, hand_len, elbow_back=True)
    pose = dict(lumbar=a["abdomen"] - a["pelvis"], thoracic=a["thorax"] - a["abdomen"],
                neck=neck_phi - a["thorax"], head=a["head"] - neck_phi, hip=thigh_phi - a["pelvis"],
                knee=shank_phi - thigh_phi, shoulder=phi_ua - a["thorax"], elbow=phi_fa - phi_ua)
    L = []
    L.append(f"# GENERATED by models/tools/occupant.py: do not edit by hand (edit the script and rerun it).")
    L.append(f"# {p['desc']}.")
    L.append("# Body: de Leva (1996) segments scaled to the body file (see the URDF). Angles, contact geometry and")
    L.append("# every spring carry their provenance in the comments; ASSUMED = no offline source and no fit target.")
    L.append("# Laboratory platform: seat pan, backrest, footrest (and wheel) all move with the `seat` channel, as in")
    L.append("# the apparent-mass studies the validation targets come from (feet on a footrest moving with the seat).")
    L.append("# Springs fitted jointly (models/fits/occupant-joint.yaml) against")
    L.append("#   dataset:data/biodynamics/curves/boileau-wu-rakheja-1998-idealised-stht.csv (erect-no-backrest),")
    L.append("#   dataset:data/biodynamics/curves/wang-rakheja-boileau-2004-nvf-am.csv (normal-no-backrest),")
    L.append("#   dataset:data/biodynamics/curves/wang-rakheja-boileau-2004-bvf-am.csv (normal-backrest-vertical),")
    L.append("#   dataset:data/biodynamics/curves/wang-rakheja-boileau-2004-bif-am.csv (normal-backrest-12)")
    L.append("#   and the static apparent mass of five postures; Boileau et al.'s apparent mass and the Fairley & Griffin")
    L.append("#   1-DoF curve were held out (validation only).")
    L.append("schema: 1")
    L.append(f"name: {name}")
    L.append(f"description: {p['desc']}")
    L.append(f"model: {urdf_rel}")
    L.append("gravity: 9.80665")
    L.append("root:")
    L.append("  link: pelvis")
    L.append(f"  position: [{root[0]:.5f}, 0.0, {root[1]:.5f}]   # hip joint centres; the ischial point is at the seat-pan origin")
    L.append(f"  pitch_deg: {a['pelvis']:.3f}                  # pelvis orientation (see models/tools/occupant.py)")
    L.append("  free: [x, z, pitch]")
    L.append("pose:                             # deg, from the segment orientations of this posture")
    for j, v in pose.items():
        L.append(f"  {j}: {v:.4f}")
    L.append("joints:")
    joints = dict(JOINTS)
    if p.get("pregnant"):
        for axis in ("x", "z"):
            k, c, _ = JOINTS[f"visc_{axis}"]
            ratio = UTERUS_MASS / viscera_mass
            joints[f"uterus_{axis}"] = (k * ratio, c * ratio, JOINTS[f"uterus_{axis}"][2])
    else:
        joints.pop("uterus_x"), joints.pop("uterus_z")
    for j, (k, c, note) in joints.items():
        L.append(spring_line(j, k, c, note))
    L.append("supports:")
    L.append("  seat_pan: { input: seat }")
    L.append(f"  floor:    {{ input: seat, origin: [{sole_w[0]:.5f}, 0.0, {sole_w[1]:.5f}] }}   # footrest under the soles")
    contacts = [("ischial", "pelvis", g["ischial"], "seat_pan", True),
                ("thigh", "thighs", g["thigh_contact"], "seat_pan", True),
                ("feet", "feet", g["sole"], "floor", True)]
    if p["backrest"] is not None:
        back_w = add(add(root, rot(a["pelvis"], g["lumbar"])), rot(a["abdomen"], g["lumbar_back"]))
        L.append(f"  backrest: {{ input: seat, origin: [{back_w[0]:.5f}, 0.0, {back_w[1]:.5f}], pitch_deg: {90.0 - p['backrest']:.1f} }}"
                 f"   # reclined {p['backrest']:.0f} deg from vertical")
        contacts += [("lumbar_back", "abdomen", g["lumbar_back"], "backrest", True),
                     ("thoracic_back", "thorax", g["thoracic_back"], "backrest", True)]
    if p.get("wheel"):
        L.append(f"  steering_wheel: {{ input: seat, origin: [{hand_w[0]:.5f}, 0.0, {hand_w[1]:.5f}], pitch_deg: {WHEEL_NORMAL_PITCH} }}"
                 "   # rim where the hands are")
        contacts.append(("hands_wheel", "forearms", g["hand"], "steering_wheel", False))
    else:
        contacts.append(("hands_lap", "forearms", g["hand"], "link:thighs", True))
    L.append("couplings:")
    for cname, lk, pt, target, uni in contacts:
        (kn, cn), (ks, cs), note = CONTACTS[cname]
        if cname == "ischial" and p["backrest"] is not None:
            kn *= BACK_SEAT_RATIO
            note = note + "; " + BACK_SEAT_NOTE
        extra = dict(CONTACT_LAWS.get(cname, {}))
        if p.get("car_seat") and cname in CAR_SEAT:
            extra.pop("normal_series", None), extra.pop("shear_series", None)
            extra["notes"] = [n for n in extra.get("notes", []) if not n.startswith(("normal:", "shear:"))]
            extra["notes"] = extra["notes"] + CAR_SEAT[cname]["notes"]
            extra.update({k: v for k, v in CAR_SEAT[cname].items() if k != "notes"})
        L.append(f"  - name: {cname}")
        L.append(f"    a: {{ link: {lk}, point: [{pt[0]:.5f}, 0.0, {pt[1]:.5f}] }}")
        if target.startswith("link:"):
            L.append(f"    b: {{ link: {target[5:]} }}")
        else:
            L.append(f"    b: {{ support: {target} }}")
        L.append(f"    # {note}")
        for why in extra.get("notes", []):
            L.append(f"    # {why}")
        L.append(f"    normal: {{ stiffness: {fmt(kn)}, damping: {fmt(cn)}{series_text(extra.get('normal_series'))} }}")
        no_share = ", preload: false" if extra.get("shear_preload") is False else ""
        L.append(f"    shear:  {{ stiffness: {fmt(ks)}, damping: {fmt(cs)}{no_share}{series_text(extra.get('shear_series'))} }}")
        if "pitch" in extra:
            kp, cp = extra["pitch"]
            L.append(f"    pitch:  {{ stiffness: {fmt(kp)}, damping: {fmt(cp)} }}")
        L.append(f"    unilateral: {'true' if uni else 'false'}")
    L.append("inputs:")
    L.append("  seat: [z, x]")
    L.append("sensors:")
    L.append(f"  head:    {{ link: head, point: [0.0, 0.0, {g['head_com'][1]:.5f}] }}   # head centre of mass")
    L.append(f"  t1:      {{ link: thorax, point: [0.0, 0.0, {g['neck'][1]:.5f}] }}   # C7/T1")
    L.append("  l3:      { link: abdomen, point: [0.0, 0.0, 0.0] }   # lumbar joint (omphalion, ~L3/L4)")
    L.append("  pelvis:  { link: pelvis, point: [0.0, 0.0, 0.0] }    # hip joint centres")
    L.append("  viscera: { link: viscera, point: [0.0, 0.0, 0.0] }")
    L.append("preload: hold")
    return "\n".join(L) + "\n"


def main():
    models = {
        "occupant-14dof-male": ("models/bodies/male-50th.yaml", False),
        "occupant-14dof-female": ("models/bodies/female-50th.yaml", False),
        "occupant-16dof-female-pregnant": ("models/bodies/female-50th.yaml", True),
    }
    built = {}
    for name, (path, pregnant) in models.items():
        text, seg, g, s_l = urdf(path, name, pregnant)
        open(os.path.join(ROOT, "models", name + ".urdf"), "w").write(text)
        built[name] = (seg, g, s_l)
    for pname, p in POSTURES.items():
        model = ("occupant-16dof-female-pregnant" if p.get("pregnant")
                 else "occupant-14dof-female" if p.get("female") else "occupant-14dof-male")
        seg, g, s_l = built[model]
        text = posture(pname, p, seg, g, s_l, f"../models/{model}.urdf", VISCERA_SHARE * seg["middle_trunk"]["m"])
        open(os.path.join(ROOT, "postures", pname + ".yaml"), "w").write(text)
    print(f"wrote {len(models)} URDFs and {len(POSTURES)} postures", file=sys.stderr)


if __name__ == "__main__":
    main()
