#!/usr/bin/env python3
"""Independent reference for the published multibody models (Lagrange's equations, sympy): several free roots,
bushings with a pitch component, series (cushion) elements and `preload: hold`.

A sibling of lagrange.py sharing its conventions (R(θ), frames, coupling deflections along b's axes, δ̇ the total
derivative; see tests/reference/README.md) and none of the engine's code. It reads the posture YAML and the URDF it
names, builds T, V and D symbolically, places the preloads by the engine's documented rule (docs/model-format.md,
Preload) and writes, for each posture, as it ships (gravity 0: the papers' linear models) and with gravity
9.80665 (the same file, preload: hold): M, K, C at the equilibrium, the series elements, undamped natural frequencies, damped
eigenvalues (state space with one first-order state per series element), and the seat-z FRFs (transmissibilities,
apparent masses) at the Boileau et al. (1998) frequencies.

Usage:  python3 tests/reference/published.py [-o tests/data/published_reference.json]
Needs:  sympy, numpy, pyyaml, mpmath.
"""

import argparse
import cmath
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import mpmath
import numpy as np
import sympy as sp
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lagrange import Frames, input_symbols, num, parse_urdf, rot, x_axis, z_axis  # noqa: E402  (the shared conventions)

mpmath.mp.dps = 40

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
DEFAULT_OUT = os.path.join(REPO, "tests", "data", "published_reference.json")
POSTURES = [
    ("postures/published/liang-chiang-2008-no-backrest.yaml", 71.32),
    ("postures/published/liang-chiang-2008-backrest-12.yaml", 71.32),
    ("postures/published/liang-chiang-2008-backrest-21.yaml", 71.32),
    ("postures/published/liang-chiang-2008-no-backrest-damping-swapped.yaml", 71.32),
    ("postures/published/cho-yoon-2001-backrest-21.yaml", 56.8),
]
# Boileau, Wu & Rakheja (1998) Table 1 frequencies (Liang & Chiang 2008 Table 1), Hz.
BOILEAU_HZ = [0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0]


def _f(x):
    x = float(x)
    return 0.0 if abs(x) < 1e-30 else x


class Published(Frames):
    """One posture: symbolic energies, preload placement, linearisation."""

    def __init__(self, posture_path, posture=None, gravity=None):
        if posture is None:
            with open(posture_path) as f:
                posture = yaml.safe_load(f)
        self.P = P = posture
        self.path = posture_path
        self.urdf_path = os.path.normpath(os.path.join(os.path.dirname(posture_path), P["model"]))
        self.links, self.joints = parse_urdf(self.urdf_path)
        self.g = num(P.get("gravity", 9.80665)) if gravity is None else num(gravity)
        deg = sp.pi / 180
        roots = P["roots"] if "roots" in P else [P["root"]]
        single = "root" in P
        self.dof_names, self.q0_exact = [], []
        self.root_cfg = []
        for rc in roots:
            pos = rc["position"]
            val = {"x": num(pos[0]), "z": num(pos[2]), "pitch": num(rc.get("pitch_deg", 0.0)) * deg}
            free = rc.get("free", [])
            names = {}
            for d in ("x", "z", "pitch"):
                if d in free:
                    names[d] = len(self.dof_names)
                    self.dof_names.append(("root_" if single else rc["link"] + "_") + d)
                    self.q0_exact.append(val[d])
            self.root_cfg.append((rc["link"], val, names))
        self.moving_joints = [j for j in self.joints if j["type"] != "fixed"]
        self.joint_dof = {}
        for j in self.moving_joints:
            self.joint_dof[j["name"]] = len(self.dof_names)
            self.dof_names.append(j["name"])
            v = num((P.get("pose") or {}).get(j["name"], 0.0))
            self.q0_exact.append(v * deg if j["type"] in ("revolute", "continuous") else v)
        n = len(self.dof_names)
        self.n = n
        self.q = sp.Matrix(sp.symbols("q0:%d" % n))
        self.qd = sp.Matrix(sp.symbols("qd0:%d" % n))
        self.input_names, self.u, self.ud, self.channel_u = input_symbols(P["inputs"])
        self._kinematics()
        self._energies()

    # ---- kinematics: every link frame (seat-frame origin, absolute pitch) as functions of q
    def _kinematics(self):
        q = self.q
        self.frame = {}
        for link, val, names in self.root_cfg:
            x = q[names["x"]] if "x" in names else val["x"]
            z = q[names["z"]] if "z" in names else val["z"]
            th = q[names["pitch"]] if "pitch" in names else val["pitch"]
            self.frame[link] = (sp.Matrix([x, z]), th)
        pending = list(self.joints)
        while pending:
            progressed = False
            for j in list(pending):
                if j["parent"] not in self.frame:
                    continue
                p, th = self.frame[j["parent"]]
                o, tho = p + rot(th, j["xyz"]), th + j["pitch"]
                if j["type"] in ("revolute", "continuous"):
                    child = (o, tho + sp.sign(j["axis"][1]) * q[self.joint_dof[j["name"]]])
                elif j["type"] == "prismatic":
                    a = sp.Matrix([j["axis"][0], j["axis"][2]])
                    a = a / sp.sqrt(a.dot(a))
                    child = (o + rot(tho, q[self.joint_dof[j["name"]]] * a), tho)
                else:
                    child = (o, tho)
                self.frame[j["child"]] = child
                pending.remove(j)
                progressed = True
            assert progressed, "joints not reachable from the roots"
        for name, L in self.links.items():
            assert name in self.frame, "link %s is neither a root nor reachable from one" % name

    def support(self, name):
        return self.support_frame(name)

    # ---- energies and the spring list
    def _energies(self):
        P = self.P
        T, Vg, self.total_mass = sp.Integer(0), sp.Integer(0), sp.Integer(0)
        for name, L in self.links.items():
            if L is None:
                continue
            pc = self.point(name, L["com"])
            vc, thd = self.dt(pc), self.dt(self.frame[name][1])
            T += sp.Rational(1, 2) * L["mass"] * vc.dot(vc) + sp.Rational(1, 2) * L["iyy"] * thd ** 2
            Vg += L["mass"] * self.g * pc[1]
            self.total_mass += L["mass"]
        self.T, self.Vg = T, Vg
        # every spring: deflection expression δ(q, u), its law, and (for couplings) the force direction on the body
        self.springs = []

        def block(b):
            b = b or {}
            ser = b.get("series")
            return {"k": num(b.get("stiffness", 0)), "c": num(b.get("damping", 0)),
                    "series": None if not ser else (num(ser.get("stiffness", 0)), num(ser.get("damping", 0))),
                    "preload": b.get("preload", True)}

        for jn, spec in (P.get("joints") or {}).items():
            i = self.joint_dof[jn]
            self.springs.append(dict(block(spec), name=jn, delta=self.q[i], support=None, axis=None))
        for cpl in P.get("couplings", []):
            a = cpl["a"]
            pA = self.point(a["link"], sp.Matrix([num(a["point"][0]), num(a["point"][2])]))
            thA = self.frame[a["link"]][1]
            b = cpl["b"]
            if "support" in b:
                place, o, phi, phi_now = self.support(b["support"])
                pbl = (sp.Matrix([num(b["point"][0]), num(b["point"][2])]) if "point" in b
                       else rot(-phi, self.at_posture(pA) - o))
                pB, thB, sup = place(pbl), phi_now, b["support"]
            else:
                ob, thb = self.frame[b["link"]]
                pbl = (sp.Matrix([num(b["point"][0]), num(b["point"][2])]) if "point" in b
                       else rot(-self.at_posture(thb), self.at_posture(pA) - self.at_posture(ob)))
                pB, thB, sup = ob + rot(thb, pbl), thb, None
            d = pA - pB
            nb, tb = z_axis(thB), x_axis(thB)
            for comp, delta, axis in (("normal", nb.dot(d), nb), ("shear", tb.dot(d), tb),
                                      ("pitch", thA - thB, None)):
                if comp not in cpl or cpl[comp] is None:
                    continue
                self.springs.append(dict(block(cpl[comp]), name="%s.%s" % (cpl["name"], comp), delta=delta,
                                         support=sup, axis=axis))
        for s in self.springs:
            if s["series"]:
                k1, ks = s["k"], s["series"][0]
                s["keq"] = k1 * ks / (k1 + ks)
                assert s["c"] + s["series"][1] > 0, "series element without damping: " + s["name"]
            else:
                s["keq"] = s["k"]

    def place_rests(self):
        """Rest deflections: `free` = posture values; `hold` = the engine's rule (K_s Δ = −r(q0), share k·GΔ)."""
        sub0 = dict(zip(self.q, self.q0_exact))
        sub0.update({s: 0 for s in self.u})
        d0 = [s["delta"].subs(sub0) for s in self.springs]
        mode = self.P.get("preload", "hold")
        if mode == "free":
            return d0, None
        assert mode == "hold"
        G = sp.Matrix([[sp.diff(s["delta"], qi).subs(sub0) for qi in self.q] for s in self.springs])
        kpre = [s["keq"] if s["preload"] else 0 for s in self.springs]
        r0 = sp.Matrix([sp.diff(self.Vg, qi).subs(sub0) for qi in self.q])     # residual with springs relaxed
        Gm = mpmath.matrix([[mpmath.mpf(sp.N(x, 50)) for x in row] for row in G.tolist()])
        Ks = Gm.T * mpmath.diag([mpmath.mpf(sp.N(k, 50)) for k in kpre]) * Gm
        rv = mpmath.matrix([mpmath.mpf(sp.N(x, 50)) for x in r0])
        if self.g == 0:   # no weight: nothing to share (r(q0) = 0)
            Delta = mpmath.matrix(len(self.q), 1)
        else:
            Delta = mpmath.lu_solve(Ks, -rv)
        share = Gm * Delta
        rests = [sp.Float(mpmath.mpf(sp.N(d0[i], 50)) - (share[i] if kpre[i] != 0 else 0), 45)
                 for i in range(len(self.springs))]
        return rests, [float(x) for x in Delta]

    def build(self):
        rests, self.sag = self.place_rests()
        self.rests = rests
        Vs, D = sp.Integer(0), sp.Integer(0)
        for s, r in zip(self.springs, rests):
            Vs += sp.Rational(1, 2) * s["keq"] * (s["delta"] - r) ** 2
            if not s["series"]:
                D += sp.Rational(1, 2) * s["c"] * self.dt(s["delta"]) ** 2
        self.V = self.Vg + Vs
        self.D = D
        q, qd, u, ud = self.q, self.qd, self.u, self.ud
        zr = {x: 0 for x in list(qd) + list(ud)}
        gradV = sp.Matrix([sp.diff(self.V, x) for x in q])
        gradD = sp.Matrix([sp.diff(D, x) for x in qd])
        args = list(q) + list(u)
        mk = lambda e: sp.lambdify(args, e, modules="mpmath", cse=True)
        self.f = {"M": mk(sp.hessian(self.T, qd)), "K": mk(gradV.jacobian(q)), "Bd": mk(-gradV.jacobian(u)),
                  "C": mk(gradD.jacobian(qd).subs(zr)), "Bv": mk(-gradD.jacobian(ud).subs(zr)),
                  "Q": mk(-gradV), "V": mk(self.V)}
        # per spring: value, gradients and (for support couplings) the force direction and its u-derivative
        self.f_spring = []
        for s in self.springs:
            e = s["delta"]
            item = {"d": mk(e), "g": mk(sp.Matrix([sp.diff(e, x) for x in q]).T),
                    "gu": mk(sp.Matrix([sp.diff(e, x) for x in u]).T) if len(u) else None}
            if s["axis"] is not None and s["support"] is not None:
                item["axis"] = mk(s["axis"])
                item["axis_u"] = mk(s["axis"].jacobian(u))
            self.f_spring.append(item)
        self.sup_names = list(self.P["supports"].keys())
        self.f_sens = {}
        for name, sd in self.P["sensors"].items():
            p = self.point(sd["link"], sp.Matrix([num(sd["point"][0]), num(sd["point"][2])]))
            e = sp.Matrix([p[0], p[1], self.frame[sd["link"]][1]])
            self.f_sens[name] = (mk(e), mk(e.jacobian(q)))

    # ---- evaluation at the equilibrium
    def equilibrium(self):
        q0 = [mpmath.mpf(sp.N(x, 50)) for x in self.q0_exact]
        zu = [mpmath.mpf(0)] * len(self.u)
        qv = list(q0)
        for it in range(60):
            Qv = self.f["Q"](*(qv + zu))
            if mpmath.norm(Qv) < mpmath.mpf(10) ** -32:
                break
            step = mpmath.lu_solve(self.f["K"](*(qv + zu)), Qv)
            qv = [qv[i] + step[i] for i in range(len(qv))]
        self.q_eq = qv
        return qv

    def linear(self):
        qv = self.q_eq
        args = qv + [mpmath.mpf(0)] * len(self.u)
        L = {k: self.f[k](*args) for k in ("M", "K", "C", "Bd", "Bv", "Q")}
        sp_items = []
        for s, fn, r in zip(self.springs, self.f_spring, self.rests):
            d = fn["d"](*args)
            item = {"name": s["name"], "k": s["k"], "c": s["c"], "series": s["series"], "keq": s["keq"],
                    "g": fn["g"](*args), "gu": fn["gu"](*args) if fn["gu"] is not None else None,
                    "f0": mpmath.mpf(sp.N(s["keq"], 50)) * (d - mpmath.mpf(sp.N(r, 50))), "support": s["support"]}
            if "axis" in fn:
                item["axis"] = fn["axis"](*args)
                item["axis_u"] = fn["axis_u"](*args)
            sp_items.append(item)
        L["springs"] = sp_items
        L["S"] = {n: f[1](*args) for n, f in self.f_sens.items()}
        # static support forces: Σ −f0 axis over support couplings
        L["static"] = {}
        for name in self.sup_names:
            F = mpmath.matrix(2, 1)
            for it in sp_items:
                if it["support"] == name and "axis" in it:
                    F -= it["f0"] * it["axis"]
            L["static"][name] = F
        self.lin = L
        return L

    # ---- frequency response per unit input displacement (= per unit input acceleration for T)
    def frf(self, freqs, inp=0):
        L, n = self.lin, self.n
        M, K, C = L["M"], L["K"], L["C"]
        Bd = [L["Bd"][i, inp] for i in range(n)]
        Bv = [L["Bv"][i, inp] for i in range(n)]
        out = {"T": {s: {"x": [], "z": [], "pitch": []} for s in L["S"]},
               "AM": {s: {"x": [], "z": []} for s in self.sup_names}}
        for f in freqs:
            w = 2 * mpmath.pi * mpmath.mpf(f)
            s = mpmath.mpc(0, w)
            A = K + s * C + s * s * M
            rhs = mpmath.matrix(n, 1)
            for i in range(n):
                rhs[i] = Bd[i] + s * Bv[i]
            Zs = []
            for it in L["springs"]:
                if it["series"]:
                    k1, c1 = mpmath.mpf(sp.N(it["k"], 50)), mpmath.mpf(sp.N(it["c"], 50))
                    ks, cs = (mpmath.mpf(sp.N(x, 50)) for x in it["series"])
                    Z1, Z2 = k1 + c1 * s, ks + cs * s
                    Z = Z1 * Z2 / (Z1 + Z2)
                    dZ = Z - mpmath.mpf(sp.N(it["keq"], 50))
                    g = it["g"]
                    gu = it["gu"][inp] if it["gu"] is not None else 0
                    for i in range(n):
                        for j in range(n):
                            A[i, j] += dZ * g[i] * g[j]
                        rhs[i] -= dZ * g[i] * gu
                else:
                    Z = mpmath.mpf(sp.N(it["k"], 50)) + mpmath.mpf(sp.N(it["c"], 50)) * s
                Zs.append(Z)
            Q = mpmath.lu_solve(A, rhs)
            for name, S in L["S"].items():
                r = S * Q
                for k, d in enumerate(("x", "z", "pitch")):
                    out["T"][name][d].append(complex(r[k]))
            acc = -w * w
            for name in self.sup_names:
                F = mpmath.matrix(2, 1)
                for it, Z in zip(L["springs"], Zs):
                    if it["support"] != name or "axis" not in it:
                        continue
                    gu = it["gu"][inp] if it["gu"] is not None else 0
                    dd = sum(it["g"][j] * Q[j] for j in range(n)) + gu
                    au = mpmath.matrix([it["axis_u"][0, inp], it["axis_u"][1, inp]])
                    F -= Z * dd * it["axis"] + it["f0"] * au
                out["AM"][name]["x"].append(complex(F[0] / acc))
                out["AM"][name]["z"].append(complex(F[1] / acc))
        return out

    # ---- modes
    def state_matrix(self):
        L, n = self.lin, self.n
        M = np.array(L["M"].tolist(), dtype=float)
        K = np.array(L["K"].tolist(), dtype=float)
        C = np.array(L["C"].tolist(), dtype=float)
        ser = [it for it in L["springs"] if it["series"]]
        ns = len(ser)
        Kb = K.copy()
        for it in ser:
            g = np.array([float(x) for x in it["g"]])
            Kb -= float(it["keq"]) * np.outer(g, g)
        Minv = np.linalg.inv(M)
        A = np.zeros((2 * n + ns, 2 * n + ns))
        A[:n, n:2 * n] = np.eye(n)
        A[n:2 * n, :n] = -Minv @ Kb
        A[n:2 * n, n:2 * n] = -Minv @ C
        for i, it in enumerate(ser):
            g = np.array([float(x) for x in it["g"]])
            k1, c1 = float(it["k"]), float(it["c"])
            ks, cs = (float(x) for x in it["series"])
            # y = deflection of the series (cushion) element; (c1+cs) y' = k1 g.q + c1 g.q' - (k1+ks) y
            row_q, row_v, row_y = k1 * g / (c1 + cs), c1 * g / (c1 + cs), -(k1 + ks) / (c1 + cs)
            j = 2 * n + i
            A[j, :n], A[j, n:2 * n], A[j, j] = row_q, row_v, row_y
            # force f = ks y + cs y' acts on the body through g
            fq, fv, fy = cs * row_q, cs * row_v, ks + cs * row_y
            A[n:2 * n, :n] -= Minv @ np.outer(g, fq)
            A[n:2 * n, n:2 * n] -= Minv @ np.outer(g, fv)
            A[n:2 * n, j] -= Minv @ g * fy
        return A, M, K

    def modes(self):
        A, M, K = self.state_matrix()
        lam = np.linalg.eigvals(A)
        lam = sorted(lam, key=lambda l: (abs(l), l.imag))
        Lc = np.linalg.cholesky(M)
        Li = np.linalg.inv(Lc)
        w2, V = np.linalg.eigh(Li @ K @ Li.T)
        shapes = Li.T @ V
        return lam, w2, shapes


def dyn_det_check(R, lam):
    """Every damped eigenvalue makes the frequency-dependent dynamic stiffness singular (independent of the state
    space used to find it): smallest singular value relative to the largest."""
    L, n = R.lin, R.n
    M = np.array(L["M"].tolist(), dtype=float)
    K = np.array(L["K"].tolist(), dtype=float)
    C = np.array(L["C"].tolist(), dtype=float)
    worst = 0.0
    for s in lam:
        A = K + s * C + s * s * M
        for it in L["springs"]:
            if it["series"]:
                g = np.array([float(x) for x in it["g"]])
                k1, c1 = float(it["k"]), float(it["c"])
                ks, cs = (float(x) for x in it["series"])
                Z1, Z2 = k1 + c1 * s, ks + cs * s
                A = A + (Z1 * Z2 / (Z1 + Z2) - float(it["keq"])) * np.outer(g, g)
        sv = np.linalg.svd(A, compute_uv=False)
        worst = max(worst, sv[-1] / sv[0])
    return worst


def selfcheck(R, case, mass_expected):
    L = R.lin
    M = np.array(L["M"].tolist(), dtype=float)
    K = np.array(L["K"].tolist(), dtype=float)
    C = np.array(L["C"].tolist(), dtype=float)
    assert abs(float(R.total_mass) - mass_expected) < 1e-9, "total mass %s" % R.total_mass
    assert np.allclose(M, M.T, atol=1e-13) and np.all(np.linalg.eigvalsh(M) > 0), "M"
    assert np.allclose(K, K.T, rtol=1e-10, atol=1e-7 * np.abs(K).max()), "K symmetric"
    assert np.allclose(C, C.T, rtol=1e-12, atol=1e-9), "C symmetric"
    # equilibrium: Q(q_eq) = 0
    args = R.q_eq + [mpmath.mpf(0)] * len(R.u)
    Qn = max(abs(x) for x in R.f["Q"](*args))
    assert Qn < 1e-25, "not in equilibrium: %s" % Qn
    # K against central differences of Q at the equilibrium and at a perturbed state
    h = mpmath.mpf(10) ** -15
    for base in (R.q_eq, [x + mpmath.mpf(0.01) * ((-1) ** i) for i, x in enumerate(R.q_eq)]):
        b = list(base) + [mpmath.mpf(0)] * len(R.u)
        Kb = R.f["K"](*b)
        for j in range(R.n):
            p, m = list(b), list(b)
            p[j] += h
            m[j] -= h
            Qp, Qm = R.f["Q"](*p), R.f["Q"](*m)
            for i in range(R.n):
                fd = -(Qp[i] - Qm[i]) / (2 * h)
                assert abs(fd - Kb[i, j]) < 1e-12 * (1 + abs(Kb[i, j])), "K vs finite differences"
    # weight balance: the supports carry the weight
    Wz = sum(float(F[1]) for F in L["static"].values())
    assert abs(Wz - float(R.total_mass * R.g)) < 1e-9 * (1 + float(R.total_mass * R.g)), "weight balance"
    # FRF limits as f -> 0: the body follows the seat, apparent masses add up to the body mass
    lo = R.frf([1e-4])
    Tz = lo["T"]["head"]["z"][0]
    assert abs(Tz - 1) < 1e-6, "T_head_z(0) = %s" % Tz
    am = sum(lo["AM"][s]["z"][0] for s in R.sup_names)
    assert abs(am - float(R.total_mass)) < 1e-5 * float(R.total_mass), "sum AM(0) = %s" % am
    return {"max_abs_Q_at_equilibrium": float(Qn), "T_head_z_at_1e-4_Hz": [Tz.real, Tz.imag],
            "sum_AM_z_at_1e-4_Hz": [am.real, am.imag]}


def series_closed_form_check():
    """A single mass on one series coupling: AM = m Z/(Z + m s²) (issue 9), gravity 0."""
    import tempfile
    urdf = ('<?xml version="1.0"?><robot name="one"><link name="m"><inertial><origin xyz="0 0 0"/>'
            '<mass value="50"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>')
    d = tempfile.mkdtemp()
    with open(os.path.join(d, "one.urdf"), "w") as f:
        f.write(urdf)
    P = {"schema": 1, "name": "one", "model": "one.urdf", "gravity": 0.0,
         "roots": [{"link": "m", "position": [0.0, 0.0, 0.1], "free": ["z"]}], "joints": {},
         "supports": {"seat_pan": {"input": "seat"}},
         "couplings": [{"name": "c", "a": {"link": "m", "point": [0.0, 0.0, -0.1]}, "b": {"support": "seat_pan"},
                        "normal": {"stiffness": 36000, "damping": 14.7,
                                   "series": {"stiffness": 36150, "damping": 178.5}}}],
         "inputs": {"seat": ["z"]}, "sensors": {"m": {"link": "m", "point": [0.0, 0.0, 0.0]}}, "preload": "hold"}
    R = Published(os.path.join(d, "one.yaml"), posture=P)
    R.build()
    R.equilibrium()
    R.linear()
    fr = [0.5, 2.0, 5.0, 13.0]
    out = R.frf(fr)
    for i, f in enumerate(fr):
        s = 2j * math.pi * f
        Z1, Z2 = 36000 + 14.7 * s, 36150 + 178.5 * s
        Z = Z1 * Z2 / (Z1 + Z2)
        am = 50 * Z / (Z + 50 * s * s)
        assert abs(out["AM"]["seat_pan"]["z"][i] - am) < 1e-10 * abs(am), "series closed form"
        assert abs(out["T"]["m"]["z"][i] - Z / (Z + 50 * s * s)) < 1e-10, "series closed form T"
    lam, _, _ = R.modes()
    for l in lam:   # roots of m s² + Z(s) = 0 (cleared of the denominator: a cubic)
        Z1, Z2 = 36000 + 14.7 * l, 36150 + 178.5 * l
        assert abs(50 * l * l * (Z1 + Z2) + Z1 * Z2) < 1e-7 * abs(Z1 * Z2), "series eigenvalue"


def case(path, mass, gravity):
    R = Published(os.path.join(REPO, path), gravity=gravity)
    R.build()
    R.equilibrium()
    R.linear()
    checks = selfcheck(R, gravity, mass)
    lam, w2, shapes = R.modes()
    checks["dynamic_stiffness_singular_at_eigenvalues"] = dyn_det_check(R, lam)
    assert checks["dynamic_stiffness_singular_at_eigenvalues"] < 1e-9, "eigenvalues vs dynamic stiffness"
    checks["stable"] = bool(np.all(w2 > 0) and all(l.real < 0 for l in lam))
    if float(R.g) == 0:
        assert checks["stable"], "the paper's linear model (gravity 0) must be stable"
    fr = R.frf(BOILEAU_HZ)
    L = R.lin
    mat = lambda m: [[_f(m[i, j]) for j in range(m.cols)] for i in range(m.rows)]
    cplx = lambda xs: {"re": [x.real for x in xs], "im": [x.imag for x in xs], "mag": [abs(x) for x in xs]}
    frf = {}
    for s, dd in fr["T"].items():
        for d in ("x", "z", "pitch"):
            frf["T_%s_%s" % (s, d)] = cplx(dd[d])
    for s, dd in fr["AM"].items():
        for d in ("x", "z"):
            frf["AM_%s_%s" % (s, d)] = cplx(dd[d])
    series = [{"name": it["name"], "stiffness": float(it["k"]), "damping": float(it["c"]),
               "series_stiffness": float(it["series"][0]), "series_damping": float(it["series"][1]),
               "combined_stiffness": float(it["keq"]), "gradient": [_f(x) for x in it["g"]],
               "static_force_n": _f(it["f0"])} for it in L["springs"] if it["series"]]
    return R, {
        "gravity": float(R.g),
        "preload": R.P.get("preload", "hold"),
        "q_equilibrium": [_f(x) for x in R.q_eq],
        "sag_delta": R.sag,
        "M": mat(L["M"]), "K": mat(L["K"]), "C": mat(L["C"]),
        "series": series,
        "static_support_forces_n": {s: {"x": _f(F[0]), "z": _f(F[1])} for s, F in L["static"].items()},
        "spring_static_forces": {it["name"]: _f(it["f0"]) for it in L["springs"]},
        "undamped_eigenvalues_w2": [float(x) for x in w2],
        "undamped_frequencies_hz": [math.copysign(math.sqrt(abs(x)), x) / (2 * math.pi) for x in w2],
        "undamped_mode_shapes": [[float(shapes[i, k]) for i in range(R.n)] for k in range(R.n)],
        "damped_eigenvalues": [[l.real, l.imag] for l in lam],
        "frf_seat_z": frf,
        "selfcheck": checks,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--out", default=DEFAULT_OUT)
    args = ap.parse_args()
    series_closed_form_check()
    out = {
        "schema": 1,
        "generator": "tests/reference/published.py",
        "description": ("Independent Lagrange (sympy) reference for the published models (Liang & Chiang 2008, Cho & "
                        "Yoon 2001): linearisation about the static equilibrium, modes and seat:z FRFs, for each "
                        "posture as it ships (gravity 0, the papers' linear models: case as_shipped) and with gravity "
                        "9.80665 and preload: hold (case gravity_9.80665). See tests/reference/README.md."),
        "frequencies_hz": BOILEAU_HZ,
        "conventions": {
            "M": "d2T/dqd2", "K": "d2V/dq2 with every series element at its combined stiffness k1 ks/(k1+ks) "
                             "(gravity's and the preloads' geometric stiffness included)",
            "C": "d2D/dqd2 of the elements without series (a series element's dampers act through its node)",
            "series": "per series element: its own and its series k, c, the combined stiffness (in K) and the "
                      "gradient of its deflection by q; in the FRF its k1 g g^T is replaced by Z1 Zs/(Z1+Zs) g g^T",
            "undamped_frequencies_hz": "sqrt(eig(K, M))/2pi, ascending (K with the combined series stiffness)",
            "undamped_mode_shapes": "one list per frequency, by dof_names, M-normalised",
            "damped_eigenvalues": "[re, im] rad/s of the state-space matrix over (q, q', one deflection per series "
                                  "element), ascending by |lambda| then im",
            "frf_seat_z": "per unit seat:z acceleration, at frequencies_hz: T_<sensor>_<x|z|pitch> (sensor "
                          "acceleration / seat acceleration), AM_<support>_<x|z> (force the support exerts on the "
                          "body, seat frame, / seat acceleration, kg); re, im and mag",
            "matrix_layout": "row-major nested lists over dof_names",
        },
        "postures": {},
    }
    for path, mass in POSTURES:
        entry = {}
        for label, grav in (("as_shipped", None), ("gravity_9.80665", 9.80665)):
            R, res = case(path, mass, grav)
            entry[label] = res
            print("%-55s %-9s undamped Hz: %s" % (path, label,
                  " ".join("%.3f" % f for f in res["undamped_frequencies_hz"])))
            print("    |T_head_z| at 4, 5, 6.3 Hz: %s" % " ".join(
                "%.3f" % res["frf_seat_z"]["T_head_z"]["mag"][BOILEAU_HZ.index(f)] for f in (4.0, 5.0, 6.3)))
        entry.update({"posture": path, "model": os.path.relpath(R.urdf_path, REPO), "total_mass_kg": float(R.total_mass),
                      "dof_names": R.dof_names, "input_names": R.input_names, "support_names": R.sup_names,
                      "sensor_names": list(R.P["sensors"].keys())})
        out["postures"][os.path.splitext(os.path.basename(path))[0]] = entry
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    os.replace(tmp, args.out)
    print("wrote", os.path.relpath(args.out, REPO))


if __name__ == "__main__":
    sys.exit(main())
