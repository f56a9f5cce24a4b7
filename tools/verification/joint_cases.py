"""The joints' part of tools/verification_report: the cases of tests/verification/joints_*_test.cpp
run through the command line (`flexdyn run MODEL --out DIR --quiet`) and evaluated from nodes.csv,
joints.csv, energy.csv, reactions.csv and summary.json. `sections(ctx)` returns markdown with
headings from `###` (the driver writes `## Joints`).

The models are those the tests write as text, written here with the same numbers (Python's repr
gives the same doubles as the tests' 17-digit `num`), and models_dynamic/spin_up.yaml changed as
the spin-up test changes it. The references are computed here as in the tests, independently of
flexdyn: the elliptic integral of the pendulum's period, Lagrange's equations of the double
pendulum integrated by RK4, the slider-crank's and the four-bar's closed forms, the Timoshenko
beam's deflection and the spring hinge's moment balance. The tolerances of the verdicts are the
tests'. The Bauchau et al. (2016) four-bar is not run here: its paragraph quotes
docs/joint_benchmarks.md.
"""

import math
import re

import common
import dynamic_cases
from dynamic_cases import num, slope, zero_crossings
from static_cases import wrap

PREFIX = "joints_"
SPIN_UP_FILE = "tests/verification/models_dynamic/spin_up.yaml"
G = 9.81


def verdict(ok):
    return dynamic_cases.verdict(ok)


def summary_violation(result):
    """summary.json's largest joint violation in the output states (positions, velocities)."""
    return max(result.stat("constraint_position"), result.stat("constraint_velocity"))


def rows_of(result, stem, key, ident):
    """The rows of one node or joint of a result file, in time order."""
    rows = [r for r in result.table(stem) if r[key] == ident]
    if not rows:
        raise common.CaseFailure(f"{result.name}: no rows of '{ident}' in {stem}.csv")
    return rows


def joint_rows(result, joint):
    return rows_of(result, "joints", "joint", joint)


def node_rows(result, node):
    return rows_of(result, "nodes", "node", node)


def column(rows, name):
    return [r[name] for r in rows]


def largest_difference(a, b):
    if len(a) != len(b) or not a:
        raise common.CaseFailure(f"histories of {len(a)} and {len(b)} rows")
    return max(abs(x - y) for x, y in zip(a, b))


# ------------------------------------------------------------------------------------------------
# 1. Physical pendulums on a revolute and a spherical joint (joints_pendulum_test.cpp)

PEND_MASS, PEND_ARM = 2.0, 0.8
PEND_INERTIA = (0.1, 0.3, 0.25)
PEND_RTOL = 1e-10
PEND_PERIODS, PEND_SAMPLES = 4, 400
PERIOD_TOLERANCE = 1e-8               # kPeriodTolerance
PEND_FORCE_TOLERANCE = 1e-8           # kForceTolerance
ROUND_OFF = 1e-12                     # kRoundOff, kKinematicRoundOff


def elliptic_k(k):
    """K(k) by the arithmetic-geometric mean (Abramowitz & Stegun 17.6.1)."""
    a, b = 1.0, math.sqrt(1.0 - k * k)
    for _ in range(40):
        if abs(a - b) <= 1e-17 * a:
            break
        a, b = 0.5 * (a + b), math.sqrt(a * b)
    return math.pi / (2.0 * a)


def pivot_inertia():
    return PEND_INERTIA[1] + PEND_MASS * PEND_ARM ** 2


def exact_period():
    return (4.0 * math.sqrt(pivot_inertia() / (PEND_MASS * G * PEND_ARM))
            * elliptic_k(math.sin(math.pi / 4)))


def pendulum_yaml():
    t = exact_period()
    inertia = dynamic_cases.vec_text(PEND_INERTIA)
    return (
        "title: physical pendulums released from 90 degrees\n"
        f"analysis: {{type: dynamic, t_end: {num(PEND_PERIODS * t)}, rtol: {num(PEND_RTOL)}, "
        f"atol: {num(1e-2 * PEND_RTOL)}}}\n"
        f"gravity: [0, 0, {num(-G)}]\n"
        "nodes:\n"
        f"  - {{id: hinged, position: [{num(PEND_ARM)}, 0, 0], mass: {num(PEND_MASS)}, "
        f"inertia: {inertia}}}\n"
        f"  - {{id: ball, position: [{num(PEND_ARM)}, 2, 0], mass: {num(PEND_MASS)}, "
        f"inertia: {inertia}}}\n"
        "joints:\n"
        "  - {id: hinge, type: revolute, nodes: [hinged, ground], at: [0, 0, 0], "
        "axis: [0, 1, 0]}\n"
        "  - {id: socket, type: spherical, nodes: [ball, ground], at: [0, 2, 0]}\n"
        f"output: {{every: {num(t / PEND_SAMPLES)}, vtk: false}}\n")


def period(t, rate):
    """Twice the least-squares slope of the rate's zero crossings (t = 0 left out) against
    their index."""
    crossings = zero_crossings(t, rate)
    return 2.0 * slope(list(range(1, len(crossings) + 1)), crossings), len(crossings)


def pendulum_checks(result):
    t_exact = exact_period()
    hinge = joint_rows(result, "hinge")
    ball = node_rows(result, "ball")
    t_r, n_r = period(column(hinge, "time"), column(hinge, "qdot"))
    t_s, n_s = period(column(ball, "time"), column(ball, "wy"))
    ip, mgd = pivot_inertia(), PEND_MASS * G * PEND_ARM
    force, moment = 0.0, 0.0
    for joint, body in (("hinge", "hinged"), ("socket", "ball")):
        for j, n in zip(joint_rows(result, joint), node_rows(result, body)):
            alpha = math.atan2(-n["z"], n["x"])
            acc, rate2 = mgd / ip * math.cos(alpha), 2.0 * mgd * math.sin(alpha) / ip
            e = (math.cos(alpha), 0.0, -math.sin(alpha))
            de = (-math.sin(alpha), 0.0, -e[0])
            expected = tuple(PEND_MASS * PEND_ARM * (acc * d - rate2 * x) for d, x in zip(de, e))
            expected = (expected[0], expected[1], expected[2] + PEND_MASS * G)
            force = max(force, common.distance((j["Fx"], j["Fy"], j["Fz"]), expected))
            moment = max(moment, common.norm((j["Mx"], j["My"], j["Mz"])))
    return dict(exact=t_exact, revolute=t_r, spherical=t_s, crossings=(n_r, n_s),
                force=force / (PEND_MASS * G), moment=moment / mgd,
                violation=summary_violation(result))


def pendulum_rows(p):
    rows = []
    for what, got, n in (("revolute", p["revolute"], p["crossings"][0]),
                         ("spherical", p["spherical"], p["crossings"][1])):
        error = got / p["exact"] - 1.0
        rows.append([f"physical pendulum from 90 degrees, {what} joint: period ({n} crossings)",
                     f"{got:.10f}", f"{p['exact']:.10f}",
                     "4 sqrt(I_p / (m g d)) K(sin 45 deg), Landau & Lifshitz 11 (A)",
                     f"{error:.1e} (tolerance {PERIOD_TOLERANCE:g})"
                     + verdict(abs(error) < PERIOD_TOLERANCE)])
    rows.append(["pendulums: joint force on the body over all outputs",
                 f"{common.sci(p['force'])} m g from m a - m g",
                 "m d (alpha'' e' - alpha'^2 e) - m g, alpha'^2 from the energy",
                 "Newton, centre of mass (A)",
                 f"tolerance {PEND_FORCE_TOLERANCE:g}"
                 + verdict(p["force"] < PEND_FORCE_TOLERANCE)])
    rows.append(["pendulums: joint moment at the joint point",
                 f"{common.sci(p['moment'])} m g d", "0", "spherical; planar swing (A)",
                 f"round-off < {ROUND_OFF:g}" + verdict(p["moment"] < ROUND_OFF)])
    return rows


# ------------------------------------------------------------------------------------------------
# 2. Double pendulum (joints_double_pendulum_test.cpp)

DP = dict(m1=1.0, a1=0.5, l1=1.0, j1=1.0 / 12, m2=1.0, a2=0.5, j2=1.0 / 12)
DP_T_END, DP_EVERY, DP_COMPARE = 10.0, 0.01, 1.0
DP_RTOL, DP_COARSE_RTOL = 1e-12, 1e-10
EARLY_AGREEMENT = 1e-9                # kEarlyAgreement
ENERGY_TOLERANCE = 1e-8               # kEnergyTolerance
MINIMUM_DECREASE = 10.0               # kMinimumDecrease


def double_pendulum_yaml(rtol):
    d = DP
    return (
        "title: double pendulum of two rigid links released horizontal\n"
        f"analysis: {{type: dynamic, t_end: {num(DP_T_END)}, rtol: {num(rtol)}, "
        f"atol: {num(1e-2 * rtol)}}}\n"
        f"gravity: [0, 0, {num(-G)}]\n"
        "nodes:\n"
        f"  - {{id: link1, position: [{num(d['a1'])}, 0, 0], mass: {num(d['m1'])}, "
        f"inertia: [0.001, {num(d['j1'])}, {num(d['j1'])}]}}\n"
        f"  - {{id: link2, position: [{num(d['l1'] + d['a2'])}, 0, 0], mass: {num(d['m2'])}, "
        f"inertia: [0.001, {num(d['j2'])}, {num(d['j2'])}]}}\n"
        "joints:\n"
        "  - {id: shoulder, type: revolute, nodes: [link1, ground], at: [0, 0, 0], "
        "axis: [0, 1, 0]}\n"
        f"  - {{id: elbow, type: revolute, nodes: [link2, link1], at: [{num(d['l1'])}, 0, 0], "
        "axis: [0, 1, 0]}\n"
        f"output: {{every: {num(DP_EVERY)}, vtk: false}}\n")


def lagrange_rate(s):
    """Lagrange's equations of the compound double pendulum, solved for the accelerations."""
    d = DP
    c, sn = math.cos(s[0] - s[1]), math.sin(s[0] - s[1])
    k = d["m2"] * d["l1"] * d["a2"]
    m11 = d["m1"] * d["a1"] ** 2 + d["j1"] + d["m2"] * d["l1"] ** 2
    m22, m12 = d["m2"] * d["a2"] ** 2 + d["j2"], k * c
    r1 = -k * sn * s[3] ** 2 + (d["m1"] * d["a1"] + d["m2"] * d["l1"]) * G * math.cos(s[0])
    r2 = k * sn * s[2] ** 2 + d["m2"] * d["a2"] * G * math.cos(s[1])
    det = m11 * m22 - m12 * m12
    return (s[2], s[3], (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det)


def rk4_history(steps, until):
    """(alpha1, alpha2, rates) at the output times up to UNTIL, classical RK4, STEPS steps per
    output interval."""
    h = DP_EVERY / steps
    s = (0.0, 0.0, 0.0, 0.0)
    out = [s]
    for _ in range(round(until / DP_EVERY)):
        for _ in range(steps):
            s = dynamic_cases.rk4_step(lagrange_rate, s, h)
        out.append(s)
    return out


def direction(alpha):
    return (math.cos(alpha), 0.0, -math.sin(alpha))


def energy_drift(result):
    """(largest, last) |energy.csv total| over the potential energy released from horizontal to
    hanging."""
    d = DP
    released = d["m1"] * G * d["a1"] + d["m2"] * G * (d["l1"] + d["a2"])
    totals = [abs(r["total"]) / released for r in result.energy()]
    return max(totals), totals[-1]


def double_pendulum_checks(result, coarse):
    d = DP
    q1 = column(joint_rows(result, "shoulder"), "q")
    q2 = column(joint_rows(result, "elbow"), "q")
    n1, n2 = node_rows(result, "link1"), node_rows(result, "link2")
    ref, ref_coarse = rk4_history(100, DP_COMPARE), rk4_history(50, DP_COMPARE)
    angle = centre = own = 0.0
    for k, (s, c) in enumerate(zip(ref, ref_coarse)):
        angle = max(angle, abs(q1[k] - s[0]), abs(q1[k] + q2[k] - s[1]))
        c1 = tuple(d["a1"] * x for x in direction(s[0]))
        c2 = tuple(d["l1"] * x + d["a2"] * y for x, y in zip(direction(s[0]), direction(s[1])))
        centre = max(centre, common.distance((n1[k]["x"], n1[k]["y"], n1[k]["z"]), c1),
                     common.distance((n2[k]["x"], n2[k]["y"], n2[k]["z"]), c2))
        own = max(own, abs(s[0] - c[0]), abs(s[1] - c[1]))
    return dict(angle=angle, centre=centre, own=own, drift=energy_drift(result),
                coarse_drift=energy_drift(coarse), steps=result.stat("steps"),
                turned=max(abs(q) for q in q2), violation=summary_violation(result))


def double_pendulum_rows(m):
    bound = m["steps"] * DP_RTOL
    (largest, last), (coarse_largest, coarse_last) = m["drift"], m["coarse_drift"]
    return [
        [f"double pendulum (two rods), t <= {DP_COMPARE:g}: angles and centres",
         f"{common.sci(m['angle'])} rad, {common.sci(m['centre'])} L",
         f"RK4 of Lagrange's equations, h = 1e-4 (its own error {common.sci(m['own'])})",
         "Lagrange's equations (A)",
         f"tolerance {EARLY_AGREEMENT:g}"
         + verdict(max(m["angle"], m["centre"]) < EARLY_AGREEMENT)],
        [f"double pendulum to t = {DP_T_END:g} (chaotic: the elbow turns "
         f"{m['turned']:.1f} rad): energy total, largest and at the end",
         f"{common.sci(largest)}, {common.sci(last)} (rtol {DP_RTOL:g}); "
         f"{common.sci(coarse_largest)}, {common.sci(coarse_last)} (rtol {DP_COARSE_RTOL:g})",
         "0 (ideal joints do no work)", "energy balance (A)",
         f"largest < {ENERGY_TOLERANCE:g}; at the end < steps x rtol = {common.sci(bound)}, "
         "falls with rtol"
         + verdict(largest < ENERGY_TOLERANCE and last < bound
                   and last * MINIMUM_DECREASE < coarse_last)],
        ["double pendulum: joint violation (summary.json)", common.sci(m["violation"]), "0",
         "projection (A)", f"round-off < {ROUND_OFF:g}" + verdict(m["violation"] < ROUND_OFF)],
    ]


# ------------------------------------------------------------------------------------------------
# 3. Slider-crank (joints_slider_crank_test.cpp)

SC_R, SC_L, SC_OMEGA = 0.5, 1.5, 2 * math.pi
SC_MASS = dict(crank=1.0, rod=2.0, slider=3.0)
SC_CRANK_JZ, SC_ROD_JZ = 0.03, 0.4
SC_T_END, SC_EVERY, SC_RTOL = 2.0, 0.01, 1e-10
DRIVE_RATE_ROUND_OFF = 1e-10          # kDriveRateRoundOff
POWER_TOLERANCE = 1e-7                # kPowerTolerance


def slider_crank_yaml():
    r, l = SC_R, SC_L
    return (
        "title: rigid slider-crank driven at constant speed\n"
        f"analysis: {{type: dynamic, t_end: {num(SC_T_END)}, rtol: {num(SC_RTOL)}, "
        f"atol: {num(1e-2 * SC_RTOL)}}}\n"
        "nodes:\n"
        f"  - {{id: crank, position: [{num(r / 2)}, 0, 0], mass: {num(SC_MASS['crank'])}, "
        f"inertia: [0.005, 0.03, {num(SC_CRANK_JZ)}]}}\n"
        f"  - {{id: rod, position: [{num(r + l / 2)}, 0, 0], mass: {num(SC_MASS['rod'])}, "
        f"inertia: [0.01, 0.4, {num(SC_ROD_JZ)}]}}\n"
        f"  - {{id: slider, position: [{num(r + l)}, 0, 0], mass: {num(SC_MASS['slider'])}, "
        "inertia: [0.1, 0.1, 0.1]}\n"
        "joints:\n"
        "  - {id: crank, type: revolute, nodes: [crank, ground], at: [0, 0, 0], axis: [0, 0, 1], "
        "drive: \"2*pi*t\"}\n"
        f"  - {{id: pin, type: spherical, nodes: [rod, crank], at: [{num(r)}, 0, 0]}}\n"
        f"  - {{id: wrist, type: universal, nodes: [rod, slider], at: [{num(r + l)}, 0, 0], "
        "axes: [[0, 1, 0], [0, 0, 1]]}\n"
        "  - {id: guide, type: prismatic, nodes: [slider, ground], axis: [1, 0, 0]}\n"
        f"output: {{every: {num(SC_EVERY)}, vtk: false}}\n")


def slider_crank_motion(t):
    """(x, v, kinetic energy) of the closed-form motion at time t."""
    r, l, w = SC_R, SC_L, SC_OMEGA
    s, c = math.sin(w * t), math.cos(w * t)
    root = math.sqrt(l * l - r * r * s * s)
    x = r * c + root
    v = -r * w * s - r * r * w * s * c / root
    gx, gy = 0.5 * (-r * w * s + v), 0.5 * r * w * c
    phi_dot = -r * w * c / root
    crank = 0.5 * (SC_CRANK_JZ + SC_MASS["crank"] * r * r / 4) * w * w
    rod = 0.5 * SC_MASS["rod"] * (gx * gx + gy * gy) + 0.5 * SC_ROD_JZ * phi_dot ** 2
    return x, v, crank + rod + 0.5 * SC_MASS["slider"] * v * v


def slider_crank_checks(result):
    slider, rod = node_rows(result, "slider"), node_rows(result, "rod")
    guide, crank = joint_rows(result, "guide"), joint_rows(result, "crank")
    energy = result.energy()
    k0 = slider_crank_motion(0.0)[2]
    h = 1e-5
    x_err = v_err = q_err = p_err = p_scale = k_err = w_err = k_max = 0.0
    for n, g, c, e, rd in zip(slider, guide, crank, energy, rod):
        t = n["time"]
        x, v, kin = slider_crank_motion(t)
        x_err, v_err = max(x_err, abs(n["x"] - x)), max(v_err, abs(n["vx"] - v))
        centre = (0.5 * (SC_R * math.cos(SC_OMEGA * t) + x), 0.5 * SC_R * math.sin(SC_OMEGA * t),
                  0.0)
        x_err = max(x_err, common.distance((rd["x"], rd["y"], rd["z"]), centre))
        q_err = max(q_err, abs(g["q"] - (x - (SC_R + SC_L))))
        k_dot = (slider_crank_motion(t + h)[2] - slider_crank_motion(t - h)[2]) / (2 * h)
        p_err, p_scale = max(p_err, abs(c["Mz"] * SC_OMEGA - k_dot)), max(p_scale, abs(k_dot))
        k_err, k_max = max(k_err, abs(e["kinetic"] - kin)), max(k_max, kin)
        w_err = max(w_err, abs(e["external_work"] - (kin - k0)))
    return dict(x=max(x_err, q_err) / SC_R, v=v_err / (SC_R * SC_OMEGA), power=p_err / p_scale,
                p_scale=p_scale, kinetic=k_err / k_max, work=w_err / k_max, k_max=k_max,
                violation=summary_violation(result), outputs=len(slider))


def slider_crank_rows(m):
    return [
        [f"slider-crank (R + S + U + P, driven), slider x and rod centre over {m['outputs']} "
         "outputs", f"{common.sci(m['x'])} r", "r cos(theta) + sqrt(l^2 - r^2 sin^2(theta))",
         "triangle O-A-B (A)", f"round-off < {ROUND_OFF:g}" + verdict(m["x"] < ROUND_OFF)],
        ["slider-crank, slider velocity", f"{common.sci(m['v'])} r w", "d/dt of the closed form",
         "triangle O-A-B (A)", f"drive-rate round-off < {DRIVE_RATE_ROUND_OFF:g}"
         + verdict(m["v"] < DRIVE_RATE_ROUND_OFF)],
        ["slider-crank, drive moment x w against dK/dt",
         f"{common.sci(m['power'])} of the largest dK/dt ({m['p_scale']:.4g})",
         "dK/dt of the closed-form kinetic energy", "power balance (A)",
         f"tolerance {POWER_TOLERANCE:g}" + verdict(m["power"] < POWER_TOLERANCE)],
        ["slider-crank, energy.csv kinetic energy and drive work",
         f"{common.sci(m['kinetic'])}, {common.sci(m['work'])} of the largest K "
         f"({m['k_max']:.4g})", "K(t), K(t) - K(0)", "closed-form motion (A)",
         f"< {2 * DRIVE_RATE_ROUND_OFF:g}, < {POWER_TOLERANCE:g}"
         + verdict(m["kinetic"] < 2 * DRIVE_RATE_ROUND_OFF and m["work"] < POWER_TOLERANCE)],
    ]


# ------------------------------------------------------------------------------------------------
# 4. Spin-up by a driven revolute joint (joints_spin_up_test.cpp)

SPIN_T_END, SPIN_RTOL, SPIN_LENGTH = 8.5, 1e-8, 10.0
SPIN_FILE_ANALYSIS = "t_end: 17.0, rtol: 1.0e-6, atol: 1.0e-7"


def spin_up_models(ctx):
    text = ctx.read_repo_file(SPIN_UP_FILE)
    if SPIN_FILE_ANALYSIS not in text:
        raise common.CaseFailure("spin_up.yaml: its analysis line has changed")
    prescribed = text.replace(SPIN_FILE_ANALYSIS, f"t_end: {num(SPIN_T_END)}, rtol: "
                              f"{num(SPIN_RTOL)}, atol: {num(0.1 * SPIN_RTOL)}")
    angle = re.search(r'angle: ("[^"]*")', prescribed).group(1)
    start, end = prescribed.index("supports:\n"), prescribed.index("output:")
    joint = (prescribed[:start] + "joints:\n"
             "  - {id: drive, type: revolute, nodes: [hub, ground], axis: [0, 0, 1],\n"
             f"     drive: {angle}}}\n" + prescribed[end:])
    return {"spin_prescribed": prescribed, "spin_joint": joint}


def spin_up_checks(prescribed, joint):
    a, b = node_rows(prescribed, "tip"), node_rows(joint, "tip")
    position = max(largest_difference(column(a, c), column(b, c)) for c in "xyz")
    velocity = max(largest_difference(column(a, c), column(b, c)) for c in ("vx", "vy", "vz"))
    v_max = max(abs(r[c]) for r in a for c in ("vx", "vy", "vz"))
    hub = rows_of(prescribed, "reactions", "node", "hub")
    drive = joint_rows(joint, "drive")
    force = max(largest_difference(column(hub, c), column(drive, c)) for c in ("Fx", "Fy", "Fz"))
    f_max = max(abs(r[c]) for r in hub for c in ("Fx", "Fy", "Fz"))
    moment = max(largest_difference(column(hub, c), column(drive, c)) for c in ("Mx", "My", "Mz"))
    m_max = max(abs(r[c]) for r in hub for c in ("Mx", "My", "Mz"))
    return dict(position=position / SPIN_LENGTH, velocity=velocity / v_max, force=force / f_max,
                moment=moment / m_max, violation=summary_violation(joint), outputs=len(a))


def spin_up_rows(m):
    pos_tol, react_tol = 10 * SPIN_RTOL, 100 * SPIN_RTOL
    return [
        [f"spin-up by a driven revolute joint (t <= {SPIN_T_END:g}, rtol {SPIN_RTOL:g}): tip "
         "position, velocity", f"{common.sci(m['position'])} L, {common.sci(m['velocity'])} of "
         "the largest", "the prescribed-rotation run", "same equations (A)",
         f"< 10 rtol = {pos_tol:g}" + verdict(max(m["position"], m["velocity"]) < pos_tol)],
        ["spin-up: joint force and moment on the hub against the support and drive reactions",
         f"{common.sci(m['force'])}, {common.sci(m['moment'])} of the largest",
         "reactions.csv of the prescribed run", "same equations (A)",
         f"< 100 rtol = {react_tol:g}" + verdict(max(m["force"], m["moment"]) < react_tol)],
    ]


# ------------------------------------------------------------------------------------------------
# 5. Two nodes welded by a rigid joint (joints_rigid_weld_test.cpp)

WELD_T_END, WELD_EVERY = 3.0, 0.02
WELD_RTOLS = (1e-10, 1e-8)
WELD_PAIRS = (("beam/1", "inner/1"), ("beam/2", "mid"), ("beam/2", "mid2"),
              ("beam/3", "outer/1"), ("tip", "tip"))
WELD_SOLVER_TOLERANCE = 1e-10         # kSolverTolerance


def weld_yaml(welded, analysis, dynamic):
    lines = [f"title: cantilever {'welded at its middle' if welded else 'in one piece'}",
             f"analysis: {{{analysis}}}", "gravity: [0, 0, -1]", "sections:",
             "  - {id: s, EA: 100, GA2: 50, GA3: 40, GJ: 1, EI2: 2, EI3: 1, rhoA: 1, rhoJ: 0.02, "
             "rhoI2: 0.01, rhoI3: 0.015}", "nodes:", "  - {id: root, position: [0, 0, 0]}",
             "  - {id: tip, position: [1, 0, 0]}"]
    if welded:
        lines += ["  - {id: mid, position: [0.5, 0, 0]}", "  - {id: mid2, position: [0.5, 0, 0]}",
                  "members:",
                  "  - {id: inner, section: s, from: root, to: mid, elements: 2, "
                  "e2: [0, 0.6, 0.8]}",
                  "  - {id: outer, section: s, from: mid2, to: tip, elements: 2, "
                  "e2: [0, 0.6, 0.8]}",
                  "joints:", "  - {id: weld, type: rigid, nodes: [mid, mid2]}"]
    else:
        lines += ["members:",
                  "  - {id: beam, section: s, from: root, to: tip, elements: 4, "
                  "e2: [0, 0.6, 0.8]}"]
    scale = ', scale: "sin(4*t)"' if dynamic else ""
    lines += ["supports:", "  - {node: root, fix: all}", "loads:",
              f"  - {{node: tip, force: [0, 0.4, 0.2], moment: [0.1, 0, 0.05]{scale}}}",
              f"output: {{every: {num(WELD_EVERY)}, elements: none, vtk: false}}"]
    return "\n".join(lines) + "\n"


def weld_models():
    out = {}
    for rtol in WELD_RTOLS:
        analysis = (f"type: dynamic, t_end: {num(WELD_T_END)}, rtol: {num(rtol)}, "
                    f"atol: {num(1e-2 * rtol)}")
        out[f"weld_whole_{rtol:g}"] = weld_yaml(False, analysis, True)
        out[f"weld_welded_{rtol:g}"] = weld_yaml(True, analysis, True)
    analysis = "type: static, steps: 4, tolerance: 1.0e-12"
    out["weld_static_whole"] = weld_yaml(False, analysis, False)
    out["weld_static_welded"] = weld_yaml(True, analysis, False)
    return out


def weld_difference(whole, welded):
    """Largest differences of positions, velocities, angular velocities (over the tip's largest
    displacement, speed, angular speed) and orientations (rad) between the two models."""
    tip = node_rows(whole, "tip")
    u_max = max(common.norm((r["ux"], r["uy"], r["uz"])) for r in tip)
    v_max = max(common.norm(dynamic_cases.velocity(r)) for r in tip)
    w_max = max(common.norm(dynamic_cases.omega(r)) for r in tip)
    out = dict(position=0.0, velocity=0.0, omega=0.0, rotation=0.0)
    for a_id, b_id in WELD_PAIRS:
        a, b = node_rows(whole, a_id), node_rows(welded, b_id)

        def largest(names, scale):
            return (max(largest_difference(column(a, c), column(b, c)) for c in names) / scale
                    if scale > 0 else 0.0)

        out["position"] = max(out["position"], largest("xyz", u_max))
        out["velocity"] = max(out["velocity"], largest(("vx", "vy", "vz"), v_max))
        out["omega"] = max(out["omega"], largest(("wx", "wy", "wz"), w_max))
        out["rotation"] = max([out["rotation"]] + [
            dynamic_cases.quaternion_distance(dynamic_cases.quaternion(x),
                                              dynamic_cases.quaternion(y))
            for x, y in zip(a, b)])
    return out


def weld_rows(r):
    rows = []
    diffs = {rtol: weld_difference(r[f"weld_whole_{rtol:g}"], r[f"weld_welded_{rtol:g}"])
             for rtol in WELD_RTOLS}
    fine, coarse = (max(diffs[rtol].values()) for rtol in WELD_RTOLS)
    for rtol in WELD_RTOLS:
        d = diffs[rtol]
        check = max(d.values()) < 1e3 * rtol
        if rtol == WELD_RTOLS[0]:
            check = check and fine * MINIMUM_DECREASE < coarse
        rows.append([f"cantilever welded at its middle by a rigid joint, dynamics, rtol {rtol:g}: "
                     "node histories against one piece",
                     f"positions {common.sci(d['position'])}, velocities "
                     f"{common.sci(d['velocity'])}, rotations {common.sci(d['rotation'])} rad, "
                     f"angular velocities {common.sci(d['omega'])}",
                     "0 (the same equations)", "lumping, MODEL_FORMAT.md (A)",
                     f"< 1000 rtol{', falls with rtol' if rtol == WELD_RTOLS[0] else ''}"
                     + verdict(check)])
    s = weld_difference(r["weld_static_whole"], r["weld_static_welded"])
    rows.append(["the same, statics (Newton, 4 load steps): node positions and rotations",
                 f"{common.sci(s['position'])}, {common.sci(s['rotation'])} rad", "0",
                 "the same equations (A)", f"< {WELD_SOLVER_TOLERANCE:g}"
                 + verdict(max(s["position"], s["rotation"]) < WELD_SOLVER_TOLERANCE)])
    rows.append(["weld violation (summary.json, rtol 1e-10)",
                 common.sci(summary_violation(r["weld_welded_1e-10"])), "0", "projection (A)",
                 f"round-off < {ROUND_OFF:g}"
                 + verdict(summary_violation(r["weld_welded_1e-10"]) < ROUND_OFF)])
    return rows


# ------------------------------------------------------------------------------------------------
# 6. The four-bar and the redundancy rule (joints_four_bar_test.cpp)

FB_A, FB_B, FB_C, FB_D, FB_OMEGA = 1.0, 3.0, 2.5, 3.0, 2 * math.pi
FB_T_END, FB_EVERY, FB_RTOL = 2.0, 0.01, 1e-10


def freudenstein_k():
    return (FB_D / FB_A, FB_D / FB_C,
            (FB_A ** 2 - FB_B ** 2 + FB_C ** 2 + FB_D ** 2) / (2 * FB_A * FB_C))


def rocker_angle(theta2, near):
    k1, k2, k3 = freudenstein_k()
    p, q, r = math.cos(theta2) - k1, math.sin(theta2), k3 - k2 * math.cos(theta2)
    theta4 = math.atan2(q, p) - math.acos(r / math.hypot(p, q))
    return near + math.remainder(theta4 - near, 2 * math.pi)


def freudenstein(theta2, theta4):
    k1, k2, k3 = freudenstein_k()
    return k1 * math.cos(theta4) - k2 * math.cos(theta2) + k3 - math.cos(theta2 - theta4)


def crank_pin(theta2):
    return (FB_A * math.cos(theta2), FB_A * math.sin(theta2), 0.0)


def rocker_pin(theta4):
    return (FB_D + FB_C * math.cos(theta4), FB_C * math.sin(theta4), 0.0)


def four_bar_yaml(redundant):
    vec = dynamic_cases.vec_text
    a, b = crank_pin(0.0), rocker_pin(rocker_angle(0.0, math.pi / 2))
    u = tuple((y - x) / FB_B for x, y in zip(a, b))
    normal = (-u[1], u[0], 0.0)

    def half(p, q):
        return tuple(0.5 * (x + y) for x, y in zip(p, q))

    lines = [f"title: rigid four-bar, {'four revolute joints' if redundant else 'R-S-U-R'}",
             f"analysis: {{type: dynamic, t_end: {num(FB_T_END)}, rtol: {num(FB_RTOL)}, "
             f"atol: {num(1e-2 * FB_RTOL)}}}", "nodes:",
             f"  - {{id: crank, position: {vec(half(a, (0.0, 0.0, 0.0)))}, mass: 1, "
             "inertia: [0.01, 0.1, 0.1]}",
             f"  - {{id: coupler, position: {vec(half(a, b))}, mass: 2, "
             "inertia: [0.5, 0.4, 1.5]}",
             f"  - {{id: rocker, position: {vec(half((FB_D, 0.0, 0.0), b))}, mass: 1.5, "
             "inertia: [0.6, 0.1, 0.8]}", "joints:",
             "  - {id: crank, type: revolute, nodes: [crank, ground], at: [0, 0, 0], "
             "axis: [0, 0, 1], drive: \"2*pi*t\"}"]
    if redundant:
        lines += [f"  - {{id: pin, type: revolute, nodes: [coupler, crank], at: {vec(a)}, "
                  "axis: [0, 0, 1]}",
                  f"  - {{id: wrist, type: revolute, nodes: [coupler, rocker], at: {vec(b)}, "
                  "axis: [0, 0, 1]}"]
    else:
        lines += [f"  - {{id: pin, type: spherical, nodes: [coupler, crank], at: {vec(a)}}}",
                  f"  - {{id: wrist, type: universal, nodes: [coupler, rocker], at: {vec(b)}, "
                  f"axes: [{vec(normal)}, [0, 0, 1]]}}"]
    lines += [f"  - {{id: rocker, type: revolute, nodes: [rocker, ground], "
              f"at: {vec((FB_D, 0.0, 0.0))}, axis: [0, 0, 1]}}",
              f"output: {{every: {num(FB_EVERY)}, vtk: false}}"]
    return "\n".join(lines) + "\n"


def four_bar_checks(result):
    theta4_0 = rocker_angle(0.0, math.pi / 2)
    crank, rocker = joint_rows(result, "crank"), joint_rows(result, "rocker")
    coupler = node_rows(result, "coupler")
    crank_err = rocker_err = residual = centre = 0.0
    swing = [theta4_0, theta4_0]
    for c, r, n in zip(crank, rocker, coupler):
        theta2, theta4 = FB_OMEGA * c["time"], theta4_0 + r["q"]
        expected = rocker_angle(theta2, theta4)
        crank_err = max(crank_err, abs(c["q"] - theta2))
        rocker_err = max(rocker_err, abs(theta4 - expected))
        residual = max(residual, abs(freudenstein(theta2, theta4)))
        middle = tuple(0.5 * (x + y) for x, y in zip(crank_pin(theta2), rocker_pin(expected)))
        centre = max(centre, common.distance((n["x"], n["y"], n["z"]), middle))
        swing = [min(swing[0], theta4), max(swing[1], theta4)]
    return dict(crank=crank_err, rocker=rocker_err, residual=residual, centre=centre / FB_A,
                swing=tuple(math.degrees(s) for s in swing), violation=summary_violation(result))


def four_bar_rows(refused, m):
    message = refused.stderr.strip()
    message = message[message.find(": ") + 2:] if ": " in message else message
    named = all(f"'{j}'" in message for j in ("crank", "pin", "wrist", "rocker"))
    count = message.split(" of the joint equations")[0]
    ok = (refused.returncode == 2 and "3 of the joint equations" in message and named
          and not refused.nodes())
    tol = ROUND_OFF
    return [
        ["rigid four-bar, four revolute joints (21 equations on 18 motions)",
         f"exit {refused.returncode}: {count} dependent equations, joints named: "
         f"{'all four' if named else 'not all'}, {len(refused.nodes())} result rows",
         "exit 2, 3 redundant equations, the joints named", "docs/joints.md's rule",
         "exit code, message" + verdict(ok)],
        [f"the same four-bar, R-S-U-R (18 equations), 2 crank turns: rocker angle "
         f"(swings {m['swing'][0]:.2f}..{m['swing'][1]:.2f} deg)",
         f"{common.sci(m['rocker'])} rad from the closed form, residual "
         f"{common.sci(m['residual'])}", "Freudenstein's equation",
         "Freudenstein 1955 (A)", f"round-off < {tol:g}"
         + verdict(max(m["rocker"], m["residual"]) < tol)],
        ["R-S-U-R four-bar: crank angle, coupler centre, joint violation",
         f"{common.sci(m['crank'])} rad, {common.sci(m['centre'])} a, "
         f"{common.sci(m['violation'])}", "w t, the loop closure, 0", "drive, geometry (A)",
         f"round-off < {tol:g}" + verdict(max(m["crank"], m["centre"], m["violation"]) < tol)],
    ]


# ------------------------------------------------------------------------------------------------
# 7. Statics: a beam on two pins and a hinge with a torsion spring (joints_statics_test.cpp)

SB_SPAN, SB_EA, SB_KGA, SB_GJ, SB_EI, SB_LOAD = 1.0, 1e6, 1e5, 1e3, 1e3, 1e-4
SB_MESHES = (32, 64)
ORDER_TOLERANCE = 1e-6                # kOrderTolerance
LINEAR_ROUND_OFF = 1e-10              # kLinearRoundOff
SB_REACTION_TOLERANCE = 1e-9          # kReactionTolerance (the beam)
SH_SPRING, SH_LOAD, SH_BAR, SH_STIFF, SH_STEPS = 2.0, 3.0, 1.0, 1e12, 4
SH_ANGLE_TOLERANCE = 1e-9             # kAngleTolerance
SH_REACTION_TOLERANCE = 1e-8          # kReactionTolerance (the hinge)


def pinned_beam_yaml(elements):
    section = (f"EA: {num(SB_EA)}, GA2: {num(SB_KGA)}, GA3: {num(SB_KGA)}, GJ: {num(SB_GJ)}, "
               f"EI2: {num(SB_EI)}, EI3: {num(SB_EI)}")
    return (
        f"title: beam simply supported by revolute joints, central load, {elements} elements\n"
        "analysis: {type: static, steps: 1, tolerance: 1.0e-12}\n"
        f"sections:\n  - {{id: s, {section}}}\n"
        "nodes:\n"
        "  - {id: left, position: [0, 0, 0]}\n"
        f"  - {{id: mid, position: [{num(SB_SPAN / 2)}, 0, 0]}}\n"
        f"  - {{id: right, position: [{num(SB_SPAN)}, 0, 0]}}\n"
        "members:\n"
        f"  - {{id: a, section: s, from: left, to: mid, elements: {elements // 2}, "
        "e2: [0, 1, 0]}\n"
        f"  - {{id: b, section: s, from: mid, to: right, elements: {elements // 2}, "
        "e2: [0, 1, 0]}\n"
        "joints:\n"
        "  - {id: left, type: revolute, nodes: [left, ground], axis: [0, 0, 1]}\n"
        "  - {id: right, type: revolute, nodes: [right, ground], axis: [0, 0, 1]}\n"
        f"loads:\n  - {{node: mid, force: [0, {num(-SB_LOAD)}, 0]}}\n"
        "output: {elements: none, vtk: false}\n")


def timoshenko_deflection():
    """(bending, total) mid-span deflection (Timoshenko & Gere):
    P L^3 / (48 EI) + P L / (4 k G A)."""
    bending = SB_LOAD * SB_SPAN ** 3 / (48.0 * SB_EI)
    return bending, bending + SB_LOAD * SB_SPAN / (4.0 * SB_KGA)


def spring_hinge_yaml():
    stiff = num(SH_STIFF)
    section = ", ".join(f"{k}: {stiff}" for k in ("EA", "GA2", "GA3", "GJ", "EI2", "EI3"))
    return (
        "title: stiff bar on a hinge with a torsion spring, dead tip load\n"
        f"analysis: {{type: static, steps: {SH_STEPS}, tolerance: 1.0e-12}}\n"
        f"sections:\n  - {{id: stiff, {section}}}\n"
        "nodes:\n  - {id: root, position: [0, 0, 0]}\n"
        f"  - {{id: tip, position: [{num(SH_BAR)}, 0, 0]}}\n"
        "members:\n  - {id: bar, section: stiff, from: root, to: tip, elements: 4}\n"
        "joints:\n"
        "  - {id: hinge, type: revolute, nodes: [root, ground], axis: [0, 0, 1], "
        f"spring: {{stiffness: {num(SH_SPRING)}}}}}\n"
        f"loads:\n  - {{node: tip, force: [0, {num(SH_LOAD)}, 0]}}\n"
        "output: {elements: none, vtk: false}\n")


def spring_angle(factor):
    """The root of k theta = f P L cos(theta), by Newton from theta = 0."""
    m, theta = factor * SH_LOAD * SH_BAR, 0.0
    for _ in range(50):
        step = (SH_SPRING * theta - m * math.cos(theta)) / (SH_SPRING + m * math.sin(theta))
        theta -= step
        if abs(step) < 1e-16:
            break
    return theta


def pinned_beam_checks(r):
    bending, w = timoshenko_deflection()
    out = dict(w=w, shear=1.0 - bending / w, meshes={}, reaction=0.0, moment=0.0)
    for n in SB_MESHES:
        result = r[f"statics_beam_{n}"]
        out["meshes"][n] = -node_rows(result, "mid")[-1]["uy"]
        for joint in ("left", "right"):
            j = joint_rows(result, joint)[-1]
            out["reaction"] = max(out["reaction"], abs(j["Fy"] / SB_LOAD - 0.5),
                                  abs(j["Fz"]) / SB_LOAD)
            out["moment"] = max(out["moment"],
                                common.norm((j["Mx"], j["My"], j["Mz"])) / (SB_LOAD * SB_SPAN))
        out.setdefault("fy", {})[n] = [joint_rows(result, j)[-1]["Fy"] for j in ("left", "right")]
    coarse, fine = (out["meshes"][n] for n in SB_MESHES)
    out["errors"] = tuple(out["meshes"][n] / w - 1.0 for n in SB_MESHES)
    out["order"] = math.log2(out["errors"][0] / out["errors"][1])
    out["extrapolated"] = fine + (fine - coarse) / 3.0
    return out


def pinned_beam_rows(m):
    n_coarse, n_fine = SB_MESHES
    (e_coarse, e_fine), w = m["errors"], m["w"]
    bending_share = 1.0 - m["shear"]
    bound = 1.0 / n_fine ** 2
    source = "Timoshenko & Gere, Mechanics of Materials (A)"
    reference = (f"{w:.8e}: P L^3 / (48 EI) + P L / (4 k G A), shear "
                 f"{100 * m['shear']:.1f} %")
    rows = []
    for n, error in zip(SB_MESHES, m["errors"]):
        predicted = -bending_share / n ** 2
        check = abs(error - predicted) < LINEAR_ROUND_OFF
        if n == n_fine:
            check = check and abs(error) < bound
        rows.append([f"beam on two revolute joints, central load P, {n} elements: mid-span "
                     "deflection", f"{m['meshes'][n]:.8e}", reference, source,
                     f"{error:.3e}; predicted -(bending part)/n^2 = {predicted:.3e}, differs by "
                     f"{common.sci(abs(error - predicted))} (tolerance {LINEAR_ROUND_OFF:g}"
                     + (f"; bound 1/n^2 = {bound:.1e}" if n == n_fine else "") + ")"
                     + verdict(check)])
    extrapolated = m["extrapolated"] / w - 1.0
    rows.append([f"the same: observed order from {n_coarse} and {n_fine} elements; Richardson "
                 "extrapolation", f"{m['order']:.6f} (error ratio {e_coarse / e_fine:.4f}); "
                 f"{m['extrapolated']:.8e}", f"2 (ratio 4); {w:.8e}",
                 "one-point linear elements; " + source,
                 f"tolerance {ORDER_TOLERANCE:g}; {common.sci(extrapolated)} (tolerance "
                 f"{LINEAR_ROUND_OFF:g})"
                 + verdict(abs(m["order"] - 2.0) < ORDER_TOLERANCE
                           and abs(extrapolated) < LINEAR_ROUND_OFF)])
    fy = m["fy"][n_fine]
    rows.append(["the same: force of each joint on the beam (joints.csv), both meshes",
                 f"Fy {fy[0]:.10g}, {fy[1]:.10g} ({n_fine} elements); largest error "
                 f"{common.sci(m['reaction'])} P, moments {common.sci(m['moment'])} P L",
                 f"P/2 = {SB_LOAD / 2:g} each, no moment", "statics, symmetry (A)",
                 f"tolerance {SB_REACTION_TOLERANCE:g}"
                 + verdict(max(m["reaction"], m["moment"]) < SB_REACTION_TOLERANCE)])
    return rows


def spring_hinge_checks(result):
    hinge, tip = joint_rows(result, "hinge"), node_rows(result, "tip")
    if len(hinge) != SH_STEPS + 1 or len(tip) != len(hinge):
        raise common.CaseFailure(f"spring hinge: {len(hinge)} rows of the hinge, "
                                 f"{len(tip)} of the tip")
    out = dict(angle=0.0, q=0.0, length=0.0, force=0.0, moment=0.0)
    for j, n in zip(hinge, tip):
        f, theta = j["time"], spring_angle(j["time"])
        out["angle"] = max(out["angle"], abs(math.atan2(n["y"], n["x"]) - theta))
        out["q"] = max(out["q"], abs(j["q"] - theta))
        out["length"] = max(out["length"],
                            abs(common.norm((n["x"], n["y"], n["z"])) - SH_BAR) / SH_BAR)
        out["force"] = max(out["force"], common.distance(
            (j["Fx"], j["Fy"], j["Fz"]), (0.0, -f * SH_LOAD, 0.0)) / SH_LOAD)
        out["moment"] = max(out["moment"], common.distance(
            (j["Mx"], j["My"], j["Mz"]), (0.0, 0.0, -SH_SPRING * theta)) / (SH_LOAD * SH_BAR))
    out.update(theta=spring_angle(1.0), q_end=hinge[-1]["q"], mz=hinge[-1]["Mz"])
    return out


def spring_hinge_rows(m):
    source = "moment balance about the hinge (A)"
    return [
        [f"stiff bar on a hinge with a torsion spring k, dead tip load P normal to it "
         f"({SH_STEPS} load steps): rotation at full load (joints.csv q)",
         f"{m['q_end']:.12f} rad", f"{m['theta']:.12f} rad: k theta = P L cos(theta), Newton",
         source, f"largest over the steps: q {common.sci(m['q'])}, tip direction "
         f"{common.sci(m['angle'])} rad, bar length {common.sci(m['length'])} L (tolerance "
         f"{SH_ANGLE_TOLERANCE:g})"
         + verdict(max(m["q"], m["angle"], m["length"]) < SH_ANGLE_TOLERANCE)],
        ["the same: moment and force of the joint on the bar (joints.csv)",
         f"Mz {m['mz']:.10f}; largest errors {common.sci(m['moment'])} P L, "
         f"{common.sci(m['force'])} P", f"-k theta = {-SH_SPRING * m['theta']:.10f}; F = -P",
         source, f"tolerance {SH_REACTION_TOLERANCE:g}"
         + verdict(max(m["moment"], m["force"]) < SH_REACTION_TOLERANCE)],
    ]


def statics_models():
    out = {f"statics_beam_{n}": pinned_beam_yaml(n) for n in SB_MESHES}
    out["statics_spring_hinge"] = spring_hinge_yaml()
    return out


# ------------------------------------------------------------------------------------------------
# 8. A pointer: the Bauchau et al. (2016) four-bar of docs/joint_benchmarks.md (not run here)

BENCHMARKS_FILE = "docs/joint_benchmarks.md"
FOUR_BAR_CHANGE_POINTS = (2.618, 7.854)   # REFERENCE.md 7, as quoted there
FOUR_BAR_CRANK_RATE = 0.6                 # REFERENCE.md 7: crank angle -0.6 t
FOUR_BAR_ROWS = ("| rotation at D (joint D's q) leaves the parallelogram branch",
                 "| rotation at D leaves the crossed branch")


def four_bar_benchmark_paragraph(ctx):
    """The change points of problem 2 beside flexdyn's as docs/joint_benchmarks.md gives them
    (read from that page, whose numbers tools/joint_benchmarks prints): the page's run takes
    51 s, too long to repeat here."""
    text = ctx.read_repo_file(BENCHMARKS_FILE)
    found = []
    for start in FOUR_BAR_ROWS:
        line = next((x for x in text.splitlines() if x.startswith(start)), None)
        match = re.search(r"\| t = ([0-9.]+) s", line or "")
        if match is None:
            raise common.CaseFailure(f"{BENCHMARKS_FILE}: no row starting '{start}'")
        found.append(match.group(1))
    # the crank is in line with the ground link when -0.6 t = -pi/2, -3 pi/2 (REFERENCE.md 7's
    # points A B D): the published times follow from the definition
    implied = [(2 * k + 1) * math.pi / 2 / FOUR_BAR_CRANK_RATE for k in range(2)]
    if any(abs(a - b) > 5e-4 for a, b in zip(implied, FOUR_BAR_CHANGE_POINTS)):
        raise common.CaseFailure("the four-bar's change points do not follow from its drive")
    return wrap(
        "The flexible four-bar with a misaligned joint of Bauchau et al. (2016, Multibody Syst "
        "Dyn 37, 29-48), problem 2 "
        "(REFERENCE.md 7, four revolute joints in a closed loop, one tilted by 5 degrees, a "
        "driven crank), is run in full in [joint_benchmarks.md](joint_benchmarks.md) "
        "(tools/joint_benchmarks, 51 s; not repeated here). Its only published numbers are the "
        "times at which the parallelogram passes its change points, t = "
        f"{FOUR_BAR_CHANGE_POINTS[0]:g} s and {FOUR_BAR_CHANGE_POINTS[1]:g} s (REFERENCE.md 7; "
        "the crank has then turned by 0.6 t = pi/2 and 3 pi/2, all joints in line). There "
        "flexdyn's "
        f"rotation at D leaves the parallelogram branch at t = {found[0]} s, onto the crossed "
        f"branch, and returns to it at t = {found[1]} s (joint_benchmarks.md, problem 2, which "
        "also compares the motion with the rigid linkage's closed form).")


# ------------------------------------------------------------------------------------------------
# The report

def models(ctx):
    out = spin_up_models(ctx)  # the longest first, so that both processes stay busy
    out.update(weld_models())
    out.update({"pendulum": pendulum_yaml(), "double_pendulum": double_pendulum_yaml(DP_RTOL),
                "double_pendulum_coarse": double_pendulum_yaml(DP_COARSE_RTOL),
                "slider_crank": slider_crank_yaml(), "four_bar_rsur": four_bar_yaml(False),
                "four_bar_revolute": four_bar_yaml(True)})
    out.update(statics_models())
    return out


EXPECTED_EXIT = {"four_bar_revolute": 2}

FILE = {k: f"joints_{k}_test.cpp" for k in ("pendulum", "double_pendulum", "slider_crank",
                                             "spin_up", "rigid_weld", "four_bar",
                                             "statics")}
TESTS = [
    ("physical pendulum: periods, joint force",
     [(FILE["pendulum"], "JointsPendulum.PeriodsMatchTheEllipticIntegral"),
      (FILE["pendulum"], "JointsPendulum.JointForceIsNewtonsLawForTheCentreOfMass")]),
    ("double pendulum: RK4, energy, joints",
     [(FILE["double_pendulum"],
       "JointsDoublePendulum.MatchesLagrangesEquationsAndKeepsEnergyAndJoints")]),
    ("slider-crank: closed form, drive power",
     [(FILE["slider_crank"],
       "JointsSliderCrank.SliderFollowsTheClosedFormAndTheDriveSuppliesThePower")]),
    ("spin-up by a driven revolute joint",
     [(FILE["spin_up"], "JointsSpinUp.DrivenRevoluteJointReproducesThePrescribedRotation")]),
    ("rigid weld: dynamics and statics",
     [(FILE["rigid_weld"], "JointsRigidWeld.DynamicsOfTwoWeldedNodesIsThatOfOneNode"),
      (FILE["rigid_weld"], "JointsRigidWeld.StaticsOfTwoWeldedNodesIsThatOfOneNode")]),
    ("four-bar: redundancy refused; R-S-U-R against Freudenstein",
     [(FILE["four_bar"], "JointsFourBar.AllRevoluteLoopIsRefusedNamingTheJoints"),
      (FILE["four_bar"], "JointsFourBar.SphericalAndUniversalLoopFollowsFreudenstein")]),
    ("statics: beam on two pins against Timoshenko; spring hinge against its closed form",
     [(FILE["statics"],
       "JointsStatics.PinnedBeamConvergesToTimoshenkoAndEachPinCarriesHalfTheLoad"),
      (FILE["statics"], "JointsStatics.TorsionSpringHingeFollowsItsClosedFormAtEveryLoadStep")]),
]


def sections(ctx):
    """The markdown of the joint cases (headings from ###)."""
    ran = ctx.run_all({PREFIX + k: v for k, v in models(ctx).items()}, expect_ok=False)
    r = {k[len(PREFIX):]: v for k, v in ran.items()}
    for name, result in r.items():
        if result.returncode != EXPECTED_EXIT.get(name, 0):
            raise common.CaseFailure(f"{name}: flexdyn exited with {result.returncode}: "
                                     f"{result.stderr.strip()}")
    rows = (pendulum_rows(pendulum_checks(r["pendulum"]))
            + double_pendulum_rows(double_pendulum_checks(r["double_pendulum"],
                                                          r["double_pendulum_coarse"]))
            + slider_crank_rows(slider_crank_checks(r["slider_crank"]))
            + spin_up_rows(spin_up_checks(r["spin_prescribed"], r["spin_joint"]))
            + weld_rows(r)
            + four_bar_rows(r["four_bar_revolute"], four_bar_checks(r["four_bar_rsur"]))
            + pinned_beam_rows(pinned_beam_checks(r))
            + spring_hinge_rows(spring_hinge_checks(r["statics_spring_hinge"])))
    text = [
        "### Results beside the references",
        wrap(
            "Rigid bodies (nodes with mass and inertia) and beams connected by joints, run "
            "through `flexdyn run` on the models of tests/verification/joints_*_test.cpp and "
            "evaluated from nodes.csv, joints.csv, energy.csv, reactions.csv and summary.json "
            "with the tests' definitions and tolerances. Pendulums: mass m = 2, centre at "
            "d = 0.8 from the pivot, J = (0.1, 0.3, 0.25), released level with the pivot; "
            "period from the zero crossings of the joint rate (joints.csv qdot, nodes.csv wy), "
            "400 outputs per period. Double pendulum: two uniform rods of length 1 on revolute "
            "joints, released horizontal. Slider-crank: r = 0.5, l = 1.5, crank driven at "
            "2 pi rad/s; its joints (revolute with drive, spherical, universal, prismatic: "
            "6 + 3 + 4 + 5 = 18 equations on 18 motions) hold no redundant equation. Spin-up: "
            "models_dynamic/spin_up.yaml to t = 8.5 at rtol 1e-8, once as written (support and "
            "prescribed rotation) and once with one driven revolute joint instead. Rigid weld: "
            "a 4-element cantilever (EI2 = 2 EI3, section axes skewed) under gravity and a "
            "varying tip load, once in one piece and once split at its middle into two "
            "coincident nodes joined by a `rigid` joint. Four-bar: crank 1, coupler 3, rocker "
            "2.5, ground 3 (a Grashof crank-rocker), crank driven at 2 pi rad/s. Statics (Newton): "
            "a beam of length 1 on revolute joints to the ground at both ends (EI = 1e3, "
            "k G A = 1e5, EA = 1e6), a central load P = 1e-4 (linear: the pins' axial force "
            "changes the deflection by less than 1e-14), on 32 and 64 elements; a bar of "
            "length 1 and stiffness 1e12 on a revolute joint to the ground with a torsion "
            "spring k = 2, a dead tip load P = 3 normal to the bar at rest. Wherever the "
            "joints and drives determine the configuration, the outputs (projected onto the "
            "joints) match the closed forms to round-off; where the motion is integrated, to "
            "the integration tolerance."),
        common.table(["case", "flexdyn", "reference", "source (grade)", "error / check"], rows),
        wrap(
            "The redundancy rule: a closed loop whose joint equations repeat each other (the "
            "rigid planar four-bar on four revolute joints) is refused before any solve, exit "
            "2, with the message \"" + first_sentence(r["four_bar_revolute"].stderr) + "\". "
            "flexdyn does not choose among the undetermined reactions (no minimum-norm "
            "solution): replacing one revolute joint of the loop by a spherical one and "
            "another by a universal one removes the three repeated equations without changing "
            "the planar motion."),
        wrap(
            "The beam's deflection converges to the Timoshenko beam's at order 2, as one-point "
            "linear elements do: such an element of length l has the nodal stiffness of the "
            "exact Timoshenko element with its shear flexibility 1 / (k G A) less l^2 / (12 EI) "
            "(MacNeal's residual bending flexibility, Computers & Structures 8, 1978), so n "
            "elements deflect less by the bending part over n^2, which is what the two meshes "
            "show, and the extrapolation of the two removes it."),
        "The joints' tests (tests/verification):",
        common.table(["case", "test"], [[case, dynamic_cases.test_cell(ctx, tests)]
                                        for case, tests in TESTS]),
        "### A published benchmark with joints",
        four_bar_benchmark_paragraph(ctx),
    ]
    return "\n\n".join(text) + "\n"


def first_sentence(stderr):
    """The refusal message without the model file's path and without the advice after ';'."""
    message = stderr.strip()
    message = message[message.find(": ") + 2:] if ": " in message else message
    return message.split(";")[0]
