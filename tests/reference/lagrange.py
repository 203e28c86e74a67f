#!/usr/bin/env python3
"""Independent reference derivation of seatdyn's planar mechanics (Lagrange's equations, sympy).

Reads tests/data/branched.yaml (and the URDF it names) with xml.etree / pyyaml, builds the kinetic energy,
potential energy and Rayleigh dissipation function symbolically from the model description, differentiates them
and writes tests/data/branched_linear.json. It shares no code or structure with the Rust engine on purpose: no
recursive composite-body algorithms, no Jacobian bookkeeping, no fixed-joint merging in the energies (the fixed
child keeps its own frame and contributes its own energy terms, which is mechanically identical to merging).

Usage:  python3 tests/reference/lagrange.py [POSTURE.yaml] [-o OUT.json]
Needs:  sympy, numpy, pyyaml (pip install sympy numpy pyyaml).
See tests/reference/README.md for the equations.
"""

import argparse
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import mpmath
import numpy as np
import sympy as sp
import yaml

mpmath.mp.dps = 40  # evaluate in 40 digits, store rounded to double

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
DEFAULT_POSTURE = os.path.join(REPO, "tests", "data", "branched.yaml")
DEFAULT_OUT = os.path.join(REPO, "tests", "data", "branched_linear.json")

# Documented perturbation Delta from the posture q0 to the evaluation state (per coordinate kind).
# Signs alternate so that no symmetry hides an error.
DELTA_BY_NAME = {
    "root_x": 0.003,       # m
    "root_z": -0.002,      # m
    "root_pitch": 0.02,    # rad
    "lumbar": -0.015,      # rad
    "neck": 0.025,         # rad
    "viscera_slide": 0.001,  # m
    "hip": -0.02,          # rad
}


def num(s):
    """Exact rational from a decimal string / float as written in the file."""
    return sp.Rational(repr(s)) if isinstance(s, float) else sp.Rational(str(s))


def vec3(text):
    return [sp.Rational(t) for t in text.split()]


def rot(th, p):
    """R(th)[x, z] = [cos th x + sin th z, -sin th x + cos th z]  (local -> parent/seat)."""
    c, s = sp.cos(th), sp.sin(th)
    return sp.Matrix([c * p[0] + s * p[1], -s * p[0] + c * p[1]])


def x_axis(th):
    return sp.Matrix([sp.cos(th), -sp.sin(th)])


def z_axis(th):
    return sp.Matrix([sp.sin(th), sp.cos(th)])


# --------------------------------------------------------------------------------------------- parsing


def parse_urdf(path):
    root = ET.parse(path).getroot()
    links = {}
    for el in root.findall("link"):
        inert = el.find("inertial")
        if inert is None:
            links[el.get("name")] = None
            continue
        o = inert.find("origin")
        xyz = vec3(o.get("xyz", "0 0 0")) if o is not None else [0, 0, 0]
        rpy = vec3(o.get("rpy", "0 0 0")) if o is not None else [0, 0, 0]
        assert all(r == 0 for r in rpy), "this reference assumes zero inertial rpy"
        links[el.get("name")] = {
            "mass": sp.Rational(inert.find("mass").get("value")),
            "com": sp.Matrix([xyz[0], xyz[2]]),
            "iyy": sp.Rational(inert.find("inertia").get("iyy")),
        }
    joints = []
    for el in root.findall("joint"):
        o = el.find("origin")
        xyz = vec3(o.get("xyz", "0 0 0")) if o is not None else [0, 0, 0]
        rpy = vec3(o.get("rpy", "0 0 0")) if o is not None else [0, 0, 0]
        ax = el.find("axis")
        axis = vec3(ax.get("xyz")) if ax is not None else [1, 0, 0]
        joints.append({
            "name": el.get("name"),
            "type": el.get("type"),
            "parent": el.find("parent").get("link"),
            "child": el.find("child").get("link"),
            "xyz": sp.Matrix([xyz[0], xyz[2]]),
            "pitch": rpy[1],
            "axis": axis,
        })
    return links, joints


# --------------------------------------------------------------------------------------------- model


def input_symbols(inputs):
    """The posture's inputs as sympy symbols, channels in file order and directions as listed: (names "ch:d",
    u, u-dot as column matrices, {channel: {x, z, pitch}} with 0 for the directions a channel lacks)."""
    names, us, uds, channel_u = [], [], [], {}
    for ch, dirs in inputs.items():
        comp = {"x": sp.Integer(0), "z": sp.Integer(0), "pitch": sp.Integer(0)}
        for d in dirs:
            names.append("%s:%s" % (ch, d))
            comp[d] = sp.Symbol("u_%s_%s" % (ch, d))
            us.append(comp[d])
            uds.append(sp.Symbol("ud_%s_%s" % (ch, d)))
        channel_u[ch] = comp
    return names, sp.Matrix(us), sp.Matrix(uds), channel_u


class Frames:
    """What every derivation here shares: points of link frames, values at the posture, total time
    derivatives and support frames (needs self.frame, self.q, self.q0_exact, self.u, self.qd, self.ud,
    self.P and self.channel_u)."""

    def point(self, link, p_local):
        p, th = self.frame[link]
        return p + rot(th, p_local)

    def at_posture(self, expr):
        return expr.subs(dict(zip(self.q, self.q0_exact)))

    def support_frame(self, name):
        """World position and pitch of a support's frame as functions of its channel's displacement."""
        s = self.P["supports"][name]
        org = s.get("origin", [0.0, 0.0, 0.0])
        o = sp.Matrix([num(org[0]), num(org[2])])
        phi = num(s.get("pitch_deg", 0.0)) * sp.pi / 180
        u = self.channel_u.get(s["input"], {"x": 0, "z": 0, "pitch": 0})
        ut = u["pitch"]
        return (lambda p_local: rot(ut, o + rot(phi, p_local)) + sp.Matrix([u["x"], u["z"]])), o, phi, phi + ut

    def dt(self, expr):
        """Total time derivative of an expression of (q, u)."""
        terms = ([sp.diff(expr, self.q[i]) * self.qd[i] for i in range(len(self.q))]
                 + [sp.diff(expr, self.u[i]) * self.ud[i] for i in range(len(self.u))])
        acc = terms[0]
        for t in terms[1:]:
            acc = acc + t
        return acc



class Reference(Frames):
    def __init__(self, posture_path):
        with open(posture_path) as f:
            self.P = yaml.safe_load(f)
        P = self.P
        self.urdf_path = os.path.normpath(os.path.join(os.path.dirname(posture_path), P["model"]))
        self.links, self.joints = parse_urdf(self.urdf_path)
        self.g = num(P.get("gravity", 9.80665))
        deg = sp.pi / 180

        # ---- generalised coordinates: free root DoFs (x, z, pitch order), then non-fixed joints in document order
        rootcfg = P["root"]
        self.root_link = rootcfg["link"]
        free = rootcfg["free"]
        pos = rootcfg["position"]
        root0 = {"x": num(pos[0]), "z": num(pos[2]), "pitch": num(rootcfg.get("pitch_deg", 0.0)) * deg}
        self.dof_names, self.q0_exact, dof_kind = [], [], []
        for d in ("x", "z", "pitch"):
            if d in free:
                self.dof_names.append("root_" + d)
                self.q0_exact.append(root0[d])
                dof_kind.append("angle" if d == "pitch" else "length")
        self.moving_joints = [j for j in self.joints if j["type"] != "fixed"]
        for j in self.moving_joints:
            self.dof_names.append(j["name"])
            v = num(P["pose"].get(j["name"], 0.0))
            if j["type"] in ("revolute", "continuous"):
                self.q0_exact.append(v * deg)
                dof_kind.append("angle")
            else:
                self.q0_exact.append(v)
                dof_kind.append("length")
        n = len(self.dof_names)
        self.q = sp.Matrix(sp.symbols("q0:%d" % n))
        self.qd = sp.Matrix(sp.symbols("qd0:%d" % n))

        self.input_names, self.u, self.ud, self.channel_u = input_symbols(P["inputs"])

        self._kinematics(root0, free)
        self._energies()

    # ---- forward kinematics: every link's frame (position in seat frame, absolute pitch) as functions of q
    def _kinematics(self, root0, free):
        q = self.q
        idx = {name: i for i, name in enumerate(self.dof_names)}
        rx = q[idx["root_x"]] if "x" in free else root0["x"]
        rz = q[idx["root_z"]] if "z" in free else root0["z"]
        rth = q[idx["root_pitch"]] if "pitch" in free else root0["pitch"]
        self.frame = {self.root_link: (sp.Matrix([rx, rz]), rth)}
        pending = list(self.joints)
        while pending:  # tree in any document order
            progressed = False
            for j in list(pending):
                if j["parent"] not in self.frame:
                    continue
                p, th = self.frame[j["parent"]]
                o = p + rot(th, j["xyz"])          # joint origin frame
                tho = th + j["pitch"]
                if j["type"] in ("revolute", "continuous"):
                    s = sp.sign(j["axis"][1])
                    assert j["axis"][0] == 0 and j["axis"][2] == 0 and s != 0
                    child = (o, tho + s * q[idx[j["name"]]])
                elif j["type"] == "prismatic":
                    a = sp.Matrix([j["axis"][0], j["axis"][2]])
                    assert j["axis"][1] == 0
                    a = a / sp.sqrt(a.dot(a))
                    child = (o + rot(tho, q[idx[j["name"]]] * a), tho)
                elif j["type"] == "fixed":
                    child = (o, tho)
                else:
                    raise ValueError("unsupported joint type " + j["type"])
                self.frame[j["child"]] = child
                pending.remove(j)
                progressed = True
            assert progressed, "URDF is not a tree rooted at " + self.root_link

    def _energies(self):
        P, g = self.P, self.g
        T = sp.Integer(0)
        Vg = sp.Integer(0)
        self.total_mass = sp.Integer(0)
        for name, L in self.links.items():
            if L is None:
                continue
            pc = self.point(name, L["com"])
            th = self.frame[name][1]
            vc = self.dt(pc)
            thd = self.dt(th)
            T += sp.Rational(1, 2) * L["mass"] * (vc.dot(vc)) + sp.Rational(1, 2) * L["iyy"] * thd ** 2
            Vg += L["mass"] * g * pc[1]
            self.total_mass += L["mass"]

        Vs = sp.Integer(0)
        D = sp.Integer(0)
        # joint spring-dampers, rest = posture value (preload: free)
        assert P.get("preload", "hold") == "free", "this reference implements preload: free"
        for i, name in enumerate(self.dof_names):
            if name.startswith("root_"):
                continue
            k = num(P["joints"][name]["stiffness"])
            c = num(P["joints"][name]["damping"])
            Vs += sp.Rational(1, 2) * k * (self.q[i] - self.q0_exact[i]) ** 2
            D += sp.Rational(1, 2) * c * self.qd[i] ** 2

        # couplings
        self.couplings = []
        for cpl in P["couplings"]:
            a = cpl["a"]
            pa_local = sp.Matrix([num(a["point"][0]), num(a["point"][2])])
            pA = self.point(a["link"], pa_local)
            b = cpl["b"]
            if "support" in b:
                place, o, phi, phi_now = self.support_frame(b["support"])
                if "point" in b:
                    pb_local = sp.Matrix([num(b["point"][0]), num(b["point"][2])])
                else:  # where A's point is in the posture, in the support frame (u = 0)
                    pb_local = rot(-phi, self.at_posture(pA) - o)
                pB = place(pb_local)
                n_b, t_b = z_axis(phi_now), x_axis(phi_now)
                target = ("support", b["support"])
            else:
                pl, thl = self.frame[b["link"]]
                if "point" in b:
                    pb_local = sp.Matrix([num(b["point"][0]), num(b["point"][2])])
                else:
                    pb_local = rot(-self.at_posture(thl), self.at_posture(pA) - self.at_posture(pl))
                pB = pl + rot(thl, pb_local)
                n_b, t_b = z_axis(thl), x_axis(thl)
                target = ("link", b["link"])
            d = pA - pB
            dn = n_b.dot(d)
            dt_ = t_b.dot(d)
            u0 = {s: 0 for s in self.u}
            dn0 = self.at_posture(dn).subs(u0)
            dt0 = self.at_posture(dt_).subs(u0)
            blk_n = cpl.get("normal", {}) or {}
            blk_t = cpl.get("shear", {}) or {}
            kn, cn = num(blk_n.get("stiffness", 0)), num(blk_n.get("damping", 0))
            kt, ct = num(blk_t.get("stiffness", 0)), num(blk_t.get("damping", 0))
            Vs += sp.Rational(1, 2) * kn * (dn - dn0) ** 2 + sp.Rational(1, 2) * kt * (dt_ - dt0) ** 2
            D += sp.Rational(1, 2) * cn * self.dt(dn) ** 2 + sp.Rational(1, 2) * ct * self.dt(dt_) ** 2
            # static force on the body at A (spring part; velocities are zero where we evaluate it)
            F = -(kn * (dn - dn0)) * n_b - (kt * (dt_ - dt0)) * t_b
            self.couplings.append({"name": cpl["name"], "target": target, "F": F,
                                   "dn": dn, "dt": dt_, "dn0": dn0, "dt0": dt0})
        self.T, self.Vg, self.Vs, self.D = T, Vg, Vs, D
        self.V = Vg + Vs

    # ---------------------------------------------------------------------------------------- evaluation
    def build(self):
        q, qd, u, ud = self.q, self.qd, self.u, self.ud
        zero_rates = {s: 0 for s in list(qd) + list(ud)}
        M = sp.hessian(self.T, qd)                       # T is quadratic in qd: exact, q-dependent
        gradV = sp.Matrix([sp.diff(self.V, s) for s in q])
        K = gradV.jacobian(q)
        Bd = -gradV.jacobian(u)
        gradD = sp.Matrix([sp.diff(self.D, s) for s in qd])
        C = gradD.jacobian(qd).subs(zero_rates)          # D quadratic in rates: exact
        Bv = -gradD.jacobian(ud).subs(zero_rates)
        Q = -gradV
        Qg = -sp.Matrix([sp.diff(self.Vg, s) for s in q])
        args = list(q) + list(u)
        mk = lambda e: sp.lambdify(args, e, modules="mpmath", cse=True)
        self.f = {"M": mk(M), "K": mk(K), "C": mk(C), "Bd": mk(Bd), "Bv": mk(Bv), "Q": mk(Q), "Qg": mk(Qg),
                  "V": mk(self.V)}
        sup = {}
        for c in self.couplings:
            if c["target"][0] == "support":
                name = c["target"][1]
                sup[name] = sup.get(name, sp.zeros(2, 1)) + c["F"]
        self.sup_names = list(self.P["supports"].keys())
        self.f_sup = {s: mk(sup.get(s, sp.zeros(2, 1))) for s in self.sup_names}
        self.f_cpl = {c["name"]: mk(sp.Matrix([c["dn"], c["dt"], c["dn0"], c["dt0"]])) for c in self.couplings}
        self.f_sens = {}
        for sname, s in self.P["sensors"].items():
            p = self.point(s["link"], sp.Matrix([num(s["point"][0]), num(s["point"][2])]))
            self.f_sens[sname] = mk(sp.Matrix([p[0], p[1], self.frame[s["link"]][1]]))
        self.f_com = mk(sp.Matrix([sum((L["mass"] * self.point(n, L["com"])[i] for n, L in self.links.items()
                                        if L is not None), sp.Integer(0)) / self.total_mass for i in (0, 1)]))

    def evaluate(self, qv):
        args = [mpmath.mpf(x) for x in qv] + [mpmath.mpf(0)] * len(self.u)
        float = _chop  # 40-digit round-off (|x| < 1e-30) is stored as 0
        fl = lambda m: [[float(m[i, j]) for j in range(m.cols)] for i in range(m.rows)]
        vec = lambda m: [float(m[i, 0]) for i in range(m.rows)]
        out = {"q": [float(x) for x in qv]}
        for key in ("M", "K", "C", "Bd", "Bv"):
            out[key] = fl(self.f[key](*args))
        out["Q"] = vec(self.f["Q"](*args))
        out["Q_gravity"] = vec(self.f["Qg"](*args))
        out["V"] = float(self.f["V"](*args))
        out["support_forces_n"] = {}
        for s in self.sup_names:
            F = self.f_sup[s](*args)
            out["support_forces_n"][s] = {"x": float(F[0]), "z": float(F[1])}
        out["coupling_deflections_m"] = {}
        for c, fn in self.f_cpl.items():
            r = fn(*args)
            out["coupling_deflections_m"][c] = {"dn": float(r[0]), "dt": float(r[1]),
                                                "dn0": float(r[2]), "dt0": float(r[3])}
        out["sensors"] = {}
        for s, fn in self.f_sens.items():
            r = fn(*args)
            out["sensors"][s] = {"x": float(r[0]), "z": float(r[1]), "pitch": float(r[2])}
        com = self.f_com(*args)
        out["com"] = {"x": float(com[0]), "z": float(com[1])}
        return out

    def equilibrium(self, q_start):
        """Newton on Q(q) = 0 (u = 0) in 40-digit arithmetic."""
        qv = [mpmath.mpf(x) for x in q_start]
        zu = [mpmath.mpf(0)] * len(self.u)
        for it in range(50):
            Qv = self.f["Q"](*(qv + zu))
            Kv = self.f["K"](*(qv + zu))
            step = mpmath.lu_solve(Kv, Qv)  # K dq = Q  (Q(q+dq) ~ Q - K dq)
            qv = [qv[i] + step[i] for i in range(len(qv))]
            if mpmath.norm(step) < mpmath.mpf(10) ** -30:
                break
        return qv, it + 1

    def merged_inertia(self):
        """Fixed-joint merging in the plane (for the loader's tests): mass, COM (link frame x, z), iyy about COM."""
        children = {}
        for j in self.joints:
            children.setdefault(j["parent"], []).append(j)
        out = {}

        def collect(link, p, th):  # bodies rigidly attached to `link`, expressed in link's frame
            items = []
            L = self.links[link]
            if L is not None:
                items.append((L["mass"], p + rot(th, L["com"]), L["iyy"]))
            for j in children.get(link, []):
                if j["type"] == "fixed":
                    items += collect(j["child"], p + rot(th, j["xyz"]), th + j["pitch"])
            return items

        for j in self.joints:
            if j["type"] == "fixed":
                continue
        for link in [self.root_link] + [j["child"] for j in self.moving_joints]:
            items = collect(link, sp.zeros(2, 1), sp.Integer(0))
            m = sum(i[0] for i in items)
            c = sum((i[0] * i[1] for i in items), sp.zeros(2, 1)) / m
            I = sum(i[2] + i[0] * (i[1] - c).dot(i[1] - c) for i in items)
            out[link] = {"mass": float(m), "com": [float(c[0]), float(c[1])], "iyy": float(sp.N(I, 30)),
                         "merged": [l for l in self._fixed_descendants(link, children)]}
        return out

    def merged_points(self):
        """Coupling/sensor points given on a fixed-joint child, expressed in the moving link they merge into."""
        parent_of = {j["child"]: j for j in self.joints}
        out = {}
        items = [("coupling:" + c["name"] + ":a", c["a"]) for c in self.P["couplings"]]
        items += [("coupling:" + c["name"] + ":b", c["b"]) for c in self.P["couplings"] if "link" in c["b"]]
        items += [("sensor:" + n, sd) for n, sd in self.P["sensors"].items()]
        for key, ref in items:
            link = ref["link"]
            host = link
            while host in parent_of and parent_of[host]["type"] == "fixed":
                host = parent_of[host]["parent"]
            if host == link:
                continue
            pts = ref.get("point", [0.0, 0.0, 0.0])
            p = self.point(link, sp.Matrix([num(pts[0]), num(pts[2])]))
            ph, thh = self.frame[host]
            loc = sp.simplify(rot(-thh, p - ph))
            loc = self.at_posture(loc)
            out[key] = {"link": link, "merged_into": host,
                        "point": [float(sp.N(loc[0], 30)), float(sp.N(loc[1], 30))]}
        return out

    def _fixed_descendants(self, link, children):
        res = []
        for j in children.get(link, []):
            if j["type"] == "fixed":
                res.append(j["child"])
                res += self._fixed_descendants(j["child"], children)
        return res


def _chop(x):
    x = float(x)
    return 0.0 if abs(x) < 1e-30 else x


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("posture", nargs="?", default=DEFAULT_POSTURE)
    ap.add_argument("-o", "--out", default=DEFAULT_OUT)
    args = ap.parse_args()

    R = Reference(args.posture)
    R.build()
    q0 = [mpmath.mpf(sp.N(x, 45)) for x in R.q0_exact]
    delta = [DELTA_BY_NAME[n] for n in R.dof_names]
    q_eval = [q0[i] + mpmath.mpf(repr(delta[i])) for i in range(len(q0))]

    at_q0 = R.evaluate(q0)
    at_eval = R.evaluate(q_eval)
    q_eq, iters = R.equilibrium(q0)
    at_eq = R.evaluate(q_eq)

    # ---- self-checks (independent of the symbolic derivatives they test)
    # 1) K is the Jacobian of -Q: central differences of Q
    h = mpmath.mpf(10) ** -12
    zu = [mpmath.mpf(0)] * len(R.u)
    Kfd = np.zeros((len(q0), len(q0)))
    for j in range(len(q0)):
        qp = list(q_eval); qm = list(q_eval)
        qp[j] += h; qm[j] -= h
        Qp, Qm = R.f["Q"](*(qp + zu)), R.f["Q"](*(qm + zu))
        for i in range(len(q0)):
            Kfd[i, j] = float(-(Qp[i] - Qm[i]) / (2 * h))
    assert np.allclose(Kfd, np.array(at_eval["K"]), rtol=1e-9, atol=1e-6), "K vs finite differences"
    # 1b) Q is -grad V, Bd is dQ/du: central differences
    for j in range(len(q0)):
        qp = list(q_eval); qm = list(q_eval)
        qp[j] += h; qm[j] -= h
        g = -(R.f["V"](*(qp + zu)) - R.f["V"](*(qm + zu))) / (2 * h)
        assert abs(float(g) - at_eval["Q"][j]) < 1e-9 * (1 + abs(at_eval["Q"][j])), "Q vs -dV/dq"
    for j in range(len(R.u)):
        up = list(zu); um = list(zu)
        up[j] += h; um[j] -= h
        Qp, Qm = R.f["Q"](*(q_eval + up)), R.f["Q"](*(q_eval + um))
        for i in range(len(q0)):
            fd = float((Qp[i] - Qm[i]) / (2 * h))
            assert abs(fd - at_eval["Bd"][i][j]) < 1e-9 * (1 + abs(fd)), "Bd vs dQ/du"
    # 2) root force balance: Q_x = sum of support forces x, Q_z = sum support z - m g (link-link forces internal)
    mg = float(R.total_mass * R.g)
    for st in (at_q0, at_eval, at_eq):
        Fx = sum(f["x"] for f in st["support_forces_n"].values())
        Fz = sum(f["z"] for f in st["support_forces_n"].values())
        assert abs(st["Q"][0] - Fx) < 1e-8 * mg and abs(st["Q"][1] - (Fz - mg)) < 1e-8 * mg, "force balance"
    # 3) M symmetric positive definite, K/C symmetric
    for st in (at_q0, at_eval):
        M = np.array(st["M"])
        assert np.allclose(M, M.T, atol=1e-14) and np.all(np.linalg.eigvalsh(M) > 0)
        assert np.allclose(np.array(st["K"]), np.array(st["K"]).T, rtol=1e-12, atol=1e-9)
        assert np.allclose(np.array(st["C"]), np.array(st["C"]).T, rtol=1e-12, atol=1e-9)
    # 4) at q0 springs are relaxed: Q is pure gravity, support forces zero
    assert np.allclose(at_q0["Q"], at_q0["Q_gravity"], rtol=0, atol=1e-9)
    assert abs(at_q0["Q"][1] + mg) < 1e-9 * mg

    out = {
        "schema": 1,
        "description": ("Independent Lagrange (sympy) reference for the branched test model: linearisation matrices "
                        "of M(q) q'' + C q' + K q = Bd u + Bv u' about q_eval = q0 + delta (q' = 0, u = u' = 0) "
                        "and about q0, generalised forces Q = -dV/dq, static support forces, sensor positions, and "
                        "the static equilibrium (preload: free). See tests/reference/README.md."),
        "generator": "tests/reference/lagrange.py",
        "posture": os.path.relpath(args.posture, REPO),
        "model": os.path.relpath(R.urdf_path, REPO),
        "gravity": float(R.g),
        "total_mass_kg": float(R.total_mass),
        "weight_n": mg,
        "dof_names": R.dof_names,
        "input_names": R.input_names,
        "support_names": R.sup_names,
        "merged_links": R.merged_inertia(),
        "points_in_merged_frame": R.merged_points(),
        "q0": [float(x) for x in q0],
        "delta": delta,
        "q_eval": [float(x) for x in q_eval],
        "conventions": {
            "M": "d2T/dqd2", "K": "d2(Vg+Vsprings)/dq2", "C": "d2D/dqd2", "Bd": "-d2V/dq du",
            "Bv": "-d2D/dqd dud", "Q": "-dV/dq", "Q_gravity": "-dVg/dq",
            "support_forces_n": "force the support exerts on the body, seat frame, spring part "
                                "(sum over couplings of -kn(dn-dn0) n_b - kt(dt-dt0) t_b)",
            "sensors": "seat-frame position of the sensor point and its link's absolute pitch (rad)",
            "coupling_deflections_m": "dn = n_b.(pA-pB), dt = t_b.(pA-pB) and their posture values",
            "matrix_layout": "row-major nested lists, rows = generalised coordinates (dof_names), "
                             "columns = dof_names (M, K, C) or input_names (Bd, Bv)",
        },
        "eval": at_eval,
        "posture_state": at_q0,
        "equilibrium": dict(at_eq, newton_iterations=iters),
    }
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    os.replace(tmp, args.out)

    print("wrote", os.path.relpath(args.out, REPO))
    print("dofs:", R.dof_names)
    print("inputs:", R.input_names)
    print("total mass %.6f kg, weight %.6f N" % (float(R.total_mass), mg))
    print("Q at q0 (gravity only):", ["%.6f" % x for x in at_q0["Q"]])
    print("Q at q_eval:", ["%.6f" % x for x in at_eval["Q"]])
    for s, F in at_eval["support_forces_n"].items():
        print("support %-9s at q_eval: Fx %+.6f  Fz %+.6f N" % (s, F["x"], F["z"]))
    for s, F in at_eq["support_forces_n"].items():
        print("support %-9s at equilibrium: Fx %+.6f  Fz %+.6f N" % (s, F["x"], F["z"]))
    print("equilibrium q:", ["%.9f" % float(x) for x in q_eq], "(%d Newton iterations)" % iters)
    print("max |K - K_fd| at q_eval: %.3e" % np.max(np.abs(Kfd - np.array(at_eval["K"]))))


if __name__ == "__main__":
    sys.exit(main())
