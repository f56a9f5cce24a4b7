"""The static half of docs/verification.md: flexdyn's static results beside the published and
analytic references of REFERENCE.md, the mesh studies of the 45-degree bend and of the
elastica, the paper's Fig. 3 (load-deflection of the 45-degree bend), the notes and the map from
cases to tests.

`sections(ctx)` generates every model, runs them side by side through `ctx.run_all`, and returns
the markdown that tools/verification_report places under its `## Statics` heading. Every number
of the text is computed here from the result files of these runs; numbers that come from
elsewhere (test tolerances, the element's documented limits) name their source. Nothing depends
on the clock or the host, so the text and the figure are the same on every regeneration.

The same cases, with tolerances, are the tests in tests/verification/*_test.cpp (the last
section maps one to the other).
"""

import math
import re
import textwrap

import common

# ------------------------------------------------------------------------------------------------
# REFERENCE.md 1: the 45-degree bend (Bathe & Bolourchi 1979, the paper's Example 1)

BEND_RADIUS = 100.0
BEND_LOAD = 600.0
BEND_EI = 1.0e7 / 12.0  # E I of the unit square, E = 1e7
BEND_EA = 1.0e7

# Section of the spectral-element result (grade B): GA = 5e6 x 5/6, GJ = 5e6 / 6, EI = 1e7 / 12.
SPECTRAL_SECTION = ("{id: square, EA: 1.0e7, GA2: 4166666.666666667, GA3: 4166666.666666667, "
                    "GJ: 833333.3333333334, EI2: 833333.3333333334, EI3: 833333.3333333334}")
# Section of the paper's model (examples/bend45.yaml): GA = G A = 5e6, GJ = 7.03e5.
PAPER_SECTION = ("{id: square, EA: 1.0e7, GA2: 5.0e6, GA3: 5.0e6, GJ: 7.03e5, "
                 "EI2: 833333.3333333334, EI3: 833333.3333333334}")

IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

SPECTRAL_SOURCE = "spectral element, kynema-fmb (B)"
SPECTRAL_TIP = (15.5685, 47.0647, 53.5776)
SVQ = "Simo & Vu-Quoc 1986, 8 elements (C)"
BB = "Bathe & Bolourchi 1979 (C)"
# (load P, source, tip position in REFERENCE.md's frame), REFERENCE.md 1
PUBLISHED_TIPS = (
    (300.0, SVQ, (22.33, 58.84, 40.08)),
    (300.0, BB, (22.5, 59.2, 39.5)),
    (600.0, SVQ, (15.79, 47.23, 53.37)),
    (600.0, BB, (15.9, 47.2, 53.4)),
)

MESHES = (8, 16, 32, 64, 128)          # relative kinematics, spectral data
PAPER_MESHES = (8, 16, 32, 64)         # paper kinematics, spectral data
FIG3_STEPS = 36                        # load steps of the Fig. 3 curves (k in steps of 0.2)
FIG3_TABLE_EVERY = 3                   # a table row every third step (k in steps of 0.6)

# Tolerances of the tests, quoted in the notes (their values and reasons are in the tests)
PUBLISHED_TOLERANCE = 0.015            # kPublishedTolerance, bend45_test.cpp
SPECTRAL_TOLERANCE = 0.01              # kSpectralTolerance, bend45_test.cpp
GCI_SAFETY_FACTOR = 1.25               # kGciSafetyFactor, bend45_test.cpp and elastica_test.cpp

# The rotation that turns the whole bend for the frame-invariance case: 2.1 rad about (1, -2, 3).
TURN_ANGLE = 2.1
TURN_AXIS = (1.0, -2.0, 3.0)

# REFERENCE.md 2: roll-up, L = 1, EI = 2
ROLL_EI = 2.0
# REFERENCE.md 3: linear cantilever, L = 1, EI = 1, GA = 100, tip load 1e-5
CANTILEVER_LOAD = 1.0e-5
CANTILEVER_GA = 100.0
CANTILEVER_MESHES = (1, 2, 8, 16, 32, 64)
# Elastica: L = EI = 1, load inclined by beta, EA = GA = 1e6
ELASTICA_BETA = 0.01
ELASTICA_EA = 1.0e6
ELASTICA_STEPS = 20
ELASTICA_ANGLES = (60, 120)
ELASTICA_MESHES = (16, 32, 64)
# The axial load with a small lateral perturbation (note 4): 1.15 P_cr, 32 elements
AXIAL_OVERLOAD = 1.15
AXIAL_CASES = ((1.0e-4, 20), (1.0e-4, 50), (1.0e-3, 20), (1.0e-3, 50))

FRAME_MODEL = "tests/verification/models/frame3d.yaml"
EXAMPLE_MODEL = "examples/bend45.yaml"


# ------------------------------------------------------------------------------------------------
# Small numerical helpers

def num(x):
    """A float as YAML text that reads back as the same double."""
    return repr(float(x))


def bend_tip0():
    """Initial tip of the bend in REFERENCE.md's frame: (R (1 - cos 45), R sin 45, 0)."""
    return (BEND_RADIUS * (1 - math.cos(math.pi / 4)), BEND_RADIUS * math.sin(math.pi / 4), 0.0)


def paper_to_reference_frame(v):
    """examples/bend45.yaml's frame (arc in x-z, load along y) to REFERENCE.md's: y and z swap."""
    return (v[0], v[2], v[1])


def relative_to_displacement(x, reference):
    """|x - x_ref| / |x_ref - x_0|: a distance relative to the reference tip displacement."""
    return common.distance(x, reference) / common.distance(reference, bend_tip0())


def richardson(coarse, fine, order):
    """Richardson extrapolation from meshes h and h/2: x_h/2 + (x_h/2 - x_h) / (2^p - 1)."""
    f = 2.0 ** order - 1.0
    return tuple(b + (b - a) / f for a, b in zip(coarse, fine))


def richardson_error(coarse, fine, order):
    """Richardson's estimate of the error of the finer result: |x_h/2 - x_h| / (2^p - 1)."""
    return common.distance(fine, coarse) / (2.0 ** order - 1.0)


def axis_angle_matrix(axis, angle):
    """Rotation matrix (rows) of ANGLE about AXIS: c I + s [n x] + (1 - c) n n^T."""
    n = common.norm(axis)
    x, y, z = (a / n for a in axis)
    c, s = math.cos(angle), math.sin(angle)
    C = 1 - c
    return ((c + x * x * C, x * y * C - z * s, x * z * C + y * s),
            (y * x * C + z * s, c + y * y * C, y * z * C - x * s),
            (z * x * C - y * s, z * y * C + x * s, c + z * z * C))


def mat_mul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))


def transpose(a):
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))


def frobenius_distance(a, b):
    return math.sqrt(sum((a[i][j] - b[i][j]) ** 2 for i in range(3) for j in range(3)))


def percent(x, digits=2):
    return common.pct(x, digits)


# ------------------------------------------------------------------------------------------------
# The exact elastica: incomplete elliptic integrals by Carlson's symmetric integrals
# (B. C. Carlson, Numerical computation of real or complex elliptic integrals, Numerical
# Algorithms 10, 1995). The duplication theorem replaces (x, y, z) by ((x + l) / 4, ...),
# l = sqrt(x y) + sqrt(y z) + sqrt(z x), and shrinks the spread of the arguments fourfold per
# step; after DUPLICATIONS steps they agree to round-off and the integrals are those of equal
# arguments. Exact to round-off (the former awk script used Simpson's rule, 20000 panels).

DUPLICATIONS = 40  # 4^-40 ~ 1e-24: far below round-off


def carlson_rf(x, y, z):
    """R_F(x, y, z) = 1/2 int_0^inf dt / sqrt((t + x)(t + y)(t + z)); R_F(a, a, a) = a^-1/2."""
    for _ in range(DUPLICATIONS):
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * sy + sy * sz + sz * sx
        x, y, z = (x + lam) / 4, (y + lam) / 4, (z + lam) / 4
    return 1.0 / math.sqrt((x + y + z) / 3)


def carlson_rd(x, y, z):
    """R_D(x, y, z) = 3/2 int_0^inf dt / (sqrt((t + x)(t + y)) (t + z)^3/2), by duplication:
    R_D(x, y, z) = 3 / (sqrt(z) (z + l)) + R_D(x', y', z') / 4; R_D(a, a, a) = a^-3/2."""
    total, scale = 0.0, 1.0
    for _ in range(DUPLICATIONS):
        sx, sy, sz = math.sqrt(x), math.sqrt(y), math.sqrt(z)
        lam = sx * sy + sy * sz + sz * sx
        total += scale * 3.0 / (sz * (z + lam))
        scale /= 4
        x, y, z = (x + lam) / 4, (y + lam) / 4, (z + lam) / 4
    return total + scale * ((x + y + 3 * z) / 5) ** -1.5


def ellip_f(phi, k):
    """F(phi, k) = int_0^phi dt / sqrt(1 - k^2 sin^2 t) = sin(phi) R_F(cos^2, 1 - k^2 sin^2, 1)."""
    s, c = math.sin(phi), math.cos(phi)
    return s * carlson_rf(c * c, 1 - k * k * s * s, 1.0)


def ellip_e(phi, k):
    """E(phi, k) = int_0^phi sqrt(1 - k^2 sin^2 t) dt = F(phi, k) - k^2 sin^3(phi) R_D(...) / 3."""
    s, c = math.sin(phi), math.cos(phi)
    y = 1 - k * k * s * s
    return s * carlson_rf(c * c, y, 1.0) - k * k * s ** 3 * carlson_rd(c * c, y, 1.0) / 3


def elastica_exact(alpha_deg, beta):
    """The post-buckled cantilever under a tip load inclined by BETA from the column (L = EI = 1)
    whose tip angle from the load line is ALPHA_DEG: (P, x_tip, y_tip) in the column's frame.
    lambda L = K(k) - F(phi0, k), k = sin(alpha / 2), sin(phi0) = sin(beta / 2) / k; along the
    load X = 2 (E(k) - E(phi0, k)) / lambda - L, across it Y = 2 k cos(phi0) / lambda
    (tests/verification/elastica_test.cpp)."""
    alpha = math.radians(alpha_deg)
    k = math.sin(alpha / 2)
    phi0 = math.asin(math.sin(beta / 2) / k)
    lam = ellip_f(math.pi / 2, k) - ellip_f(phi0, k)
    along = 2 * (ellip_e(math.pi / 2, k) - ellip_e(phi0, k)) / lam - 1
    across = 2 * k * math.cos(phi0) / lam
    return (lam * lam,
            along * math.cos(beta) + across * math.sin(beta),
            -along * math.sin(beta) + across * math.cos(beta))


# ------------------------------------------------------------------------------------------------
# Models

def bend_model(name, elements, kinematics="relative", solver="newton", parameters="rodrigues",
               steps=12, max_iterations=100, section=SPECTRAL_SECTION, q=IDENTITY):
    """The bend in REFERENCE.md's frame (arc in x-y from the origin, centre (R, 0, 0), dead load
    600 along +z at the tip); Q (rows) turns the whole problem: positions, centre, load, e2."""
    def v(x, y, z):
        return "[" + ", ".join(num(r[0] * x + r[1] * y + r[2] * z) for r in q) + "]"
    t0 = bend_tip0()
    return "".join([
        f"title: bend {name}\n",
        f"analysis: {{type: static, steps: {steps}, solver: {solver}, "
        f"max_iterations: {max_iterations}}}\n",
        f"rotations: {{parameters: {parameters}}}\nformulation: {{kinematics: {kinematics}}}\n",
        f"sections:\n  - {section}\n",
        f"nodes:\n  - {{id: root, position: {v(0, 0, 0)}}}\n",
        f"  - {{id: tip, position: {v(*t0)}}}\n",
        f"members:\n  - {{id: bend, section: square, from: root, to: tip, elements: {elements}, ",
        f"arc: {{center: {v(BEND_RADIUS, 0, 0)}}}, e2: {v(0, 0, 1)}}}\n",
        "supports:\n  - {node: root, fix: all}\n",
        f"loads:\n  - {{node: tip, force: {v(0, 0, BEND_LOAD)}}}\noutput: {{vtk: false}}\n",
    ])


def rollup_moment(turns):
    """M = 2 pi n EI / L closes the cantilever into n circles (REFERENCE.md 2)."""
    return turns * (2 * math.pi * ROLL_EI)


def rollup_model(elements, steps, solver, parameters, ea, moment, max_iterations, tolerance,
                 kinematics="relative"):
    """Straight cantilever, L = 1, EI = GJ = 2, EA = GA = EA, end moment about z."""
    return (f"analysis: {{type: static, steps: {steps}, solver: {solver}, "
            f"max_iterations: {max_iterations}, tolerance: {num(tolerance)}}}\n"
            f"rotations: {{parameters: {parameters}}}\n"
            f"formulation: {{kinematics: {kinematics}}}\n"
            f"sections:\n  - {{id: s, EA: {num(ea)}, GA2: {num(ea)}, GA3: {num(ea)}, "
            f"GJ: {num(ROLL_EI)}, EI2: {num(ROLL_EI)}, EI3: {num(ROLL_EI)}}}\n"
            "nodes:\n  - {id: root, position: [0, 0, 0]}\n  - {id: tip, position: [1, 0, 0]}\n"
            f"members:\n  - {{id: m, section: s, from: root, to: tip, elements: {elements}}}\n"
            "supports:\n  - {node: root, fix: all}\n"
            f"loads:\n  - {{node: tip, moment: [0, 0, {num(moment)}]}}\n"
            "output: {vtk: false}\n")


def cantilever_model(elements):
    """L = 1, EI = 1, GA = 100, EA = 1e4, tip load 1e-5 along y, one step (REFERENCE.md 3)."""
    return ("analysis: {type: static, steps: 1}\n"
            f"sections:\n  - {{id: s, EA: 1.0e4, GA2: {num(CANTILEVER_GA)}, "
            f"GA3: {num(CANTILEVER_GA)}, GJ: 1.0, EI2: 1.0, EI3: 1.0}}\n"
            "nodes:\n  - {id: root, position: [0, 0, 0]}\n  - {id: tip, position: [1, 0, 0]}\n"
            f"members:\n  - {{id: m, section: s, from: root, to: tip, elements: {elements}}}\n"
            "supports:\n  - {node: root, fix: all}\n"
            f"loads:\n  - {{node: tip, force: [0, {num(CANTILEVER_LOAD)}, 0]}}\n"
            "output: {vtk: false}\n")


def column_model(force_x, force_y, elements, steps=None):
    """Column of L = EI = 1 along x, clamped at the base, EA = GA = 1e6, a dead tip force."""
    ea = num(ELASTICA_EA)
    steps = ELASTICA_STEPS if steps is None else steps
    return (f"analysis: {{type: static, steps: {steps}}}\n"
            f"sections:\n  - {{id: s, EA: {ea}, GA2: {ea}, GA3: {ea}, GJ: 1.0, EI2: 1.0, "
            "EI3: 1.0}\n"
            "nodes:\n  - {id: base, position: [0, 0, 0]}\n  - {id: tip, position: [1, 0, 0]}\n"
            f"members:\n  - {{id: m, section: s, from: base, to: tip, elements: {elements}}}\n"
            "supports:\n  - {node: base, fix: all}\n"
            f"loads:\n  - {{node: tip, force: [{num(force_x)}, {num(force_y)}, 0]}}\n"
            "output: {vtk: false}\n")


def elastica_column_model(alpha_deg, elements):
    """The column under the exact elastica's load for tip angle ALPHA_DEG, inclined by beta."""
    p = elastica_exact(alpha_deg, ELASTICA_BETA)[0]
    return column_model(-p * math.cos(ELASTICA_BETA), p * math.sin(ELASTICA_BETA), elements)


def axial_column_model(perturbation, steps):
    """The column under an axial 1.15 P_cr with a lateral PERTURBATION x P (note 4)."""
    p = AXIAL_OVERLOAD * math.pi ** 2 / 4
    return column_model(-p, perturbation * p, 32, steps)


def with_kinematics_paper(text):
    """A repository model (without a `formulation:` key) switched to the paper's kinematics."""
    if re.search(r"(?m)^formulation:", text):
        raise common.CaseFailure("model already has a formulation key")
    return text.rstrip("\n") + "\nformulation: {kinematics: paper}\n"


def with_steps(text, steps):
    """examples/bend45.yaml with only its `steps:` line changed."""
    changed, count = re.subn(r"(?m)^([ \t]+steps:[ \t]*)\d+[ \t]*$", rf"\g<1>{steps}", text)
    if count != 1:
        raise common.CaseFailure(f"{EXAMPLE_MODEL}: expected one 'steps:' line, found {count}")
    return changed


def turn_matrix():
    return axis_angle_matrix(TURN_AXIS, TURN_ANGLE)


def models(ctx):
    """{name: model text} of every static case, the slowest first (runs go two at a time)."""
    m = {}
    m["lm_default"] = bend_model("lm_default", 9, solver="levenberg-marquardt", steps=6,
                                 section=PAPER_SECTION)
    m["lm_rod"] = bend_model("lm_rod", 9, solver="levenberg-marquardt", steps=6,
                             max_iterations=3000, section=PAPER_SECTION)
    m["lm_eul"] = bend_model("lm_eul", 9, solver="levenberg-marquardt", parameters="euler",
                             steps=6, max_iterations=3000, section=PAPER_SECTION)
    for ea in (1.0e2, 1.0e3, 1.0e4):
        m[f"roll_lm_ea{ea:.0f}"] = rollup_model(10, 8, "levenberg-marquardt", "rodrigues", ea,
                                                rollup_moment(1), 3000, 1.0e-12)
    for n in MESHES:
        m[f"rel{n}"] = bend_model(f"rel{n}", n)
    for n in PAPER_MESHES:
        m[f"pap{n}"] = bend_model(f"pap{n}", n, kinematics="paper")
    m["rollup_paper"] = rollup_model(10, 4, "newton", "rodrigues", 1.0e4, rollup_moment(1), 100,
                                     1.0e-12, kinematics="paper")
    example = ctx.read_repo_file(EXAMPLE_MODEL)
    m["example"] = example
    m["fig3_example"] = with_steps(example, FIG3_STEPS)
    m["fig3_spectral"] = bend_model("fig3_spectral", 128, steps=FIG3_STEPS)
    m["nine"] = bend_model("nine", 9, steps=6, section=PAPER_SECTION)
    for kin in ("relative", "paper"):
        m[f"plain9_{kin}"] = bend_model(f"plain9_{kin}", 9, kinematics=kin)
        m[f"turned_{kin}"] = bend_model(f"turned_{kin}", 9, kinematics=kin, q=turn_matrix())
    for t in (1, 2, 3):
        m[f"roll{t}"] = rollup_model(10 * t, 1, "newton", "rodrigues", 1.0e4, rollup_moment(t),
                                     100, 1.0e-12)
    for t in (1, 2):
        for par in ("rodrigues", "euler"):
            m[f"roll_lm_{par}{t}"] = rollup_model(6 * t, 4 * t, "levenberg-marquardt", par, 1.0e2,
                                                  rollup_moment(t), 100, 1.0e-12)
    m["svq"] = rollup_model(5, 1, "newton", "rodrigues", 1.0e4, 8 * math.pi, 100, 1.0e-10)
    for s in (2, 3, 4, 8):
        m[f"roll_lm_steps{s}"] = rollup_model(10, s, "levenberg-marquardt", "rodrigues", 1.0e2,
                                              rollup_moment(1), 100, 1.0e-12)
    for n in CANTILEVER_MESHES:
        m[f"cant{n}"] = cantilever_model(n)
    for a in ELASTICA_ANGLES:
        for n in ELASTICA_MESHES:
            m[f"col{a}_{n}"] = elastica_column_model(a, n)
    for pert, steps in AXIAL_CASES:
        m[axial_name(pert, steps)] = axial_column_model(pert, steps)
    frame = ctx.read_repo_file(FRAME_MODEL)
    m["frame"] = frame
    m["frame_paper"] = with_kinematics_paper(frame)
    return m


def axial_name(perturbation, steps):
    return f"axial_{perturbation:.0e}_{steps}"


EXPECTED_FAILURES = {"rollup_paper": 1}  # name: exit code (the paper kinematics' limit)
RUN_PREFIX = "statics_"  # file names in ctx.work, apart from those of the other report sections


def run_cases(ctx):
    """Runs every model in one batch; checks each exit code (0, or the expected failure).
    Returns {name: Result} under the names of `models`."""
    results = ctx.run_all({RUN_PREFIX + name: text for name, text in models(ctx).items()},
                          expect_ok=False)
    out = {}
    for prefixed, result in results.items():
        name = prefixed[len(RUN_PREFIX):]
        expected = EXPECTED_FAILURES.get(name, 0)
        if result.returncode != expected:
            raise common.CaseFailure(f"{prefixed}: flexdyn exited with {result.returncode} "
                                     f"(expected {expected}): {result.stderr.strip()}")
        out[name] = result
    return out


# ------------------------------------------------------------------------------------------------
# What the runs give

def tip(result, time=1.0):
    return result.position(time, "tip")


def example_tip(result, time=1.0):
    """The example's tip (paper frame) in REFERENCE.md's frame."""
    return paper_to_reference_frame(tip(result, time))


def largest_node_distance(a, b, time=1.0):
    """The largest distance between the same node of two runs at TIME."""
    positions = {r["node"]: (r["x"], r["y"], r["z"]) for r in a.nodes() if r["time"] == time}
    return max(common.distance((r["x"], r["y"], r["z"]), positions[r["node"]])
               for r in b.nodes() if r["time"] == time)


def turned_tip_error(plain, turned, q):
    """|x_turned - Q x_plain| / |Q x_plain| of the tip."""
    expected = common.mat_vec(q, tip(plain))
    return common.distance(tip(turned), expected) / common.norm(expected)


def turned_rotation_error(plain, turned, q, nodes=("tip", "bend/4")):
    """Largest |R' R0'^T - Q (R R0^T) Q^T| (Frobenius) over NODES: the turn of a node from its
    initial orientation, in the turned and in the plain run."""
    worst = 0.0
    for node in nodes:
        def turn(result):
            r = common.rotation_matrix(result.at(1.0, node))
            r0 = common.rotation_matrix(result.at(0.0, node))
            return mat_mul(r, transpose(r0))
        expected = mat_mul(mat_mul(q, turn(plain)), transpose(q))
        worst = max(worst, frobenius_distance(turn(turned), expected))
    return worst


class BendMeshStudy:
    """The tips of the mesh study, the Richardson limit and the observed orders."""

    def __init__(self, results):
        self.tip = {n: tip(results[f"rel{n}"]) for n in MESHES}
        self.paper_tip = {n: tip(results[f"pap{n}"]) for n in PAPER_MESHES}
        self.iterations = {n: results[f"rel{n}"].stat("iterations") for n in MESHES}
        self.paper_iterations = {n: results[f"pap{n}"].stat("iterations") for n in PAPER_MESHES}
        t = self.tip
        # the limit from 64/128 with the order observed on 32/64/128
        self.limit_order = common.observed_order(t[32], t[64], t[128])
        self.limit = richardson(t[64], t[128], self.limit_order)

    def order(self, n):
        """Observed order from mesh N and the two coarser ones (None for the two coarsest)."""
        i = MESHES.index(n)
        if i < 2:
            return None
        return common.observed_order(*(self.tip[m] for m in MESHES[i - 2:i + 1]))

    def error(self, n):
        """|tip - limit| / |limit - tip0|."""
        return relative_to_displacement(self.tip[n], self.limit)

    def kinematics_difference(self, n):
        return common.distance(self.tip[n], self.paper_tip[n])

    def estimate_64(self):
        """The 64-element error estimated from 16/32/64 alone, and its distance to the limit."""
        t = self.tip
        p = common.observed_order(t[16], t[32], t[64])
        return richardson_error(t[32], t[64], p), common.distance(t[64], self.limit)

    def limits_16_32_64(self):
        """Both kinematics extrapolated from 16/32/64 (the test's limits), and their estimates."""
        out = {}
        for kin, t in (("relative", self.tip), ("paper", self.paper_tip)):
            p = common.observed_order(t[16], t[32], t[64])
            out[kin] = (richardson(t[32], t[64], p), richardson_error(t[32], t[64], p))
        return out


def rollup_closure(result):
    """(tip distance from the root / L, rotation angle of the tip frame) at the full moment."""
    row = result.at(1.0, "tip")
    return common.norm((row["x"], row["y"], row["z"])), common.rotation_angle(row)


def cantilever_exact(n):
    """(Timoshenko's tip deflection, the exact discrete one of n one-point elements, tip
    rotation): P L^3/(3 EI) + P L/GA, less P L^3/(12 EI n^2); P L^2/(2 EI)."""
    p = CANTILEVER_LOAD
    timoshenko = p / 3 + p / CANTILEVER_GA
    return timoshenko, timoshenko - p / (12 * n * n), p / 2


def cantilever_tip(result):
    """(tip deflection along y, tip rotation about z)."""
    row = result.at(1.0, "tip")
    return row["y"], 2 * math.atan2(row["q3"], row["q0"])


def column_tip(result):
    x, y, _ = tip(result)
    return (x, y)


class ElasticaStudy:
    """Tips of the post-buckled column against the exact elastica, per tip angle and mesh."""

    def __init__(self, results):
        self.exact = {a: elastica_exact(a, ELASTICA_BETA) for a in ELASTICA_ANGLES}
        self.tip = {(a, n): column_tip(results[f"col{a}_{n}"])
                    for a in ELASTICA_ANGLES for n in ELASTICA_MESHES}

    def exact_tip(self, a):
        return self.exact[a][1:]

    def load(self, a):
        return self.exact[a][0]

    def error(self, a, n):
        return common.distance(self.tip[(a, n)], self.exact_tip(a))

    def orders(self, a):
        e = [self.error(a, n) for n in ELASTICA_MESHES]
        return [math.log2(e[i] / e[i + 1]) for i in range(len(e) - 1)]

    def gci_ratio(self, a):
        """The 32-element error over its Richardson estimate |x32 - x16| / 3."""
        return self.error(a, 32) / richardson_error(self.tip[(a, 16)], self.tip[(a, 32)], 2.0)

    def richardson_remainder(self, a):
        """Distance of the order-2 extrapolation from 16/32 to the exact tip."""
        return common.distance(richardson(self.tip[(a, 16)], self.tip[(a, 32)], 2.0),
                               self.exact_tip(a))


def frame_loads(text):
    """The loads of frame3d.yaml: [(node, force, moment, follower)], in file order."""
    block = re.search(r"(?ms)^loads:\n(.*?)(?=^\S|\Z)", text)
    if not block:
        raise common.CaseFailure(f"{FRAME_MODEL}: no loads")
    loads = []
    for line in block.group(1).splitlines():
        line = line.split("#")[0].rstrip()
        item = re.match(r"\s*- node:\s*(\S+)$", line)
        key = re.match(r"\s*(force|moment|frame):\s*(.*)$", line)
        if item:
            loads.append({"node": item.group(1), "force": (0.0, 0.0, 0.0),
                          "moment": (0.0, 0.0, 0.0), "follower": False})
        elif key and loads:
            if key.group(1) == "frame":
                loads[-1]["follower"] = key.group(2).strip() == "node"
            else:
                loads[-1][key.group(1)] = tuple(float(c) for c in
                                                key.group(2).strip("[] ").split(","))
        elif line.strip():
            raise common.CaseFailure(f"{FRAME_MODEL}: unexpected line in loads: {line!r}")
    return loads


def equilibrium_imbalance(result, loads, time):
    """|sum of reactions and loads| relative to the loads, forces and moments about the origin,
    at TIME: lever arms are the deformed positions, follower loads are turned by the node's
    Euler parameters (nodes.csv)."""
    rows = {r["node"]: r for r in result.nodes() if r["time"] == time}
    force, moment = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    force_scale = moment_scale = 0.0

    def add(x, f, m):
        for i in range(3):
            force[i] += f[i]
        moment[0] += m[0] + x[1] * f[2] - x[2] * f[1]
        moment[1] += m[1] + x[2] * f[0] - x[0] * f[2]
        moment[2] += m[2] + x[0] * f[1] - x[1] * f[0]

    for r in result.reactions():
        if r["time"] == time:
            n = rows[r["node"]]
            add((n["x"], n["y"], n["z"]), (r["Fx"], r["Fy"], r["Fz"]), (r["Mx"], r["My"], r["Mz"]))
    for load in loads:
        n = rows[load["node"]]
        x = (n["x"], n["y"], n["z"])
        f, m = load["force"], load["moment"]
        if load["follower"]:
            rot = common.rotation_matrix(n)
            f, m = common.mat_vec(rot, f), common.mat_vec(rot, m)
        f, m = tuple(time * c for c in f), tuple(time * c for c in m)
        add(x, f, m)
        force_scale += common.norm(f)
        moment_scale += common.norm(m) + common.norm(x) * common.norm(f)
    return common.norm(force) / force_scale, common.norm(moment) / moment_scale


def largest_imbalance(result, loads):
    """(force, moment, number of load steps): the largest imbalance over the loaded steps."""
    times = [t for t in result.times() if t != 0.0]
    worst = [equilibrium_imbalance(result, loads, t) for t in times]
    return max(w[0] for w in worst), max(w[1] for w in worst), len(times)


# ------------------------------------------------------------------------------------------------
# Formatting

def show(v, digits=4):
    return common.vec(v, digits)


def sci(x):
    return common.sci(x, 1)


def turns_label(t):
    return "1 turn" if t == 1 else f"{t} turns"


def fmt_order(p):
    return "-" if p is None else f"{p:.4f}"


NO_BREAK = "\u00a0"  # holds "x = 1" and "2 %" together while wrapping


def wrap(text, indent=""):
    """TEXT (any spacing) as lines of at most 96 characters; continuation lines get INDENT.
    Lines are not broken around " = " nor before " %"."""
    text = " ".join(text.split())
    for phrase in (" = ", " %"):
        text = text.replace(phrase, phrase.replace(" ", NO_BREAK))
    lines = textwrap.fill(text, width=96, subsequent_indent=indent, break_long_words=False,
                          break_on_hyphens=False)
    return lines.replace(NO_BREAK, " ")


def plural(n, word):
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def ratio_text(x):
    """A stiffness ratio such as 1.2e5, without the exponent's plus sign and leading zero."""
    mantissa, exponent = f"{x:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


# ------------------------------------------------------------------------------------------------
# Sections

def intro():
    return wrap(
        "Each case below is a model generated by tools/verification/static_cases.py and run by "
        "`flexdyn run MODEL --out DIR --quiet`; the numbers are read from its `nodes.csv`, "
        "`reactions.csv` and `summary.json`. Unless stated otherwise the relative kinematics (the "
        "default) and Newton are used. Bend positions are in REFERENCE.md's frame (arc in the x-y "
        "plane, load along +z); the example `examples/bend45.yaml` is in the paper's frame (arc "
        "in x-z, load along y) and its numbers are shown with y and z exchanged. That exchange is "
        "a reflection, not a rotation; the square section (EI2 = EI3, GA2 = GA3) makes the "
        "problem symmetric under it, so the answers correspond exactly. The bend's \"relative "
        "error\" is a distance divided by the reference tip displacement |x_ref - x_0| (about "
        f"{common.distance(SPECTRAL_TIP, bend_tip0()):.0f}).")


def results_table(r, study, elastica, loads):
    """### Results beside the references."""
    rows = []
    t128 = study.tip[128]
    rows.append(["bend, P = 600, 128 elements, spectral data", show(t128), show(SPECTRAL_TIP),
                 SPECTRAL_SOURCE,
                 f"{percent(relative_to_displacement(t128, SPECTRAL_TIP))} of the tip "
                 "displacement"])
    rows.append(["bend, P = 600, extrapolated limit (64/128)", show(study.limit),
                 show(SPECTRAL_TIP), SPECTRAL_SOURCE,
                 percent(relative_to_displacement(study.limit, SPECTRAL_TIP))])
    first = True
    for load, source, ref in PUBLISHED_TIPS:
        x = example_tip(r["example"], load / BEND_LOAD)
        what = f"bend, P = {load:.0f}, examples/bend45.yaml"
        if first:
            what += " (9 elements, paper data)"
            first = False
        err = percent(relative_to_displacement(x, ref))
        if load == 300.0 and source == BB:
            err += " (not asserted, see notes)"
        rows.append([what, show(x), show(ref), source, err])
    rows.append(["bend, 9 elements: Newton vs Levenberg-Marquardt (rodrigues)",
                 sci(largest_node_distance(r["nine"], r["lm_rod"]) / BEND_RADIUS) + " R", "0",
                 "same equations (A)", "largest node distance"])
    rows.append(["bend, 9 elements: LM rodrigues vs LM euler",
                 sci(largest_node_distance(r["lm_eul"], r["lm_rod"]) / BEND_RADIUS) + " R", "0",
                 "same rotations (A)", "largest node distance"])
    rows.append([f"bend turned by Q (axis (1, -2, 3), {TURN_ANGLE} rad): tip vs Q tip",
                 sci(turned_tip_error(r["plain9_relative"], r["turned_relative"], turn_matrix())),
                 "0", "objectivity (A)", "relative"])
    for name, what in rollup_cases():
        d, angle = rollup_closure(r[name])
        rows.append([what, f"tip {sci(d)} L from the root, frame turned {sci(angle)} rad from the "
                     f"identity ({r[name].stat('iterations')} iterations)", "0, 0",
                     "REFERENCE.md 2 (A)", f"{sci(d)} L"])
    rows.append(["roll-up M = 8 pi, L = 1, EI = 2, 5 elements, 1 step: Newton iterations",
                 str(r["svq"].stat("iterations")), "2",
                 "Simo & Vu-Quoc 1986 (their count; the shape is A)", "-"])
    paper = r["rollup_paper"]
    rows.append(["roll-up, 1 turn, `kinematics: paper`, Newton, 10 elements, 4 steps",
                 f"exit {paper.returncode} after {plural(paper.stat('steps'), 'converged step')}, "
                 f"`\"status\": \"{paper.stat('status')}\"`", "stops past 170 degrees",
                 "documented limit, docs/statics.md", "- (message in note 7)"])
    for n, kind in ((8, "w"), (64, "w"), (64, "t")):
        timo, disc, theta_exact = cantilever_exact(n)
        w, theta = cantilever_tip(r[f"cant{n}"])
        if kind == "w":
            rows.append([f"linear cantilever, {n} elements: tip deflection", f"{w:.10e}",
                         f"{timo:.10e} (Timoshenko); {disc:.10e} (exact discrete)",
                         "REFERENCE.md 3 (A)", f"{w / timo - 1:.2e}; {sci(w / disc - 1)}"])
        else:
            rows.append([f"linear cantilever, {n} elements: tip rotation", f"{theta:.10e}",
                         f"{theta_exact:.10e}", "REFERENCE.md 3 (A)",
                         sci(theta / theta_exact - 1)])
    for a in ELASTICA_ANGLES:
        x = elastica.tip[(a, 32)]
        e = elastica.exact_tip(a)
        rows.append([f"elastica, tip angle {a} deg (P = {elastica.load(a):.6f} EI/L^2), "
                     "32 elements: tip (x, y)", f"({x[0]:.6f}, {x[1]:.6f})",
                     f"({e[0]:.6f}, {e[1]:.6f})", "exact elastica, inclined load (A)",
                     f"{sci(elastica.error(a, 32))} L"])
    f, m = equilibrium_imbalance(r["frame"], loads, 1.0)
    rows.append([f"3D frame ({FRAME_MODEL}), P factor 1: sum of reactions and loads",
                 f"forces {sci(f)}, moments about the origin {sci(m)} (relative)", "0",
                 "statics (A)", "-"])
    return "\n\n".join([
        "### Results beside the references",
        intro(),
        common.table(["case", "flexdyn", "reference", "source (grade)", "relative error"], rows),
    ])


def rollup_cases():
    """(run name, table label) of the roll-ups of the results table."""
    out = [(f"roll{t}", f"roll-up, {turns_label(t)}, Newton, {10 * t} elements, 1 step")
           for t in (1, 2, 3)]
    for t in (1, 2):
        for par in ("rodrigues", "euler"):
            out.append((f"roll_lm_{par}{t}", f"roll-up, {turns_label(t)}, LM {par}, {6 * t} "
                        f"elements, {4 * t} steps"))
    return out


def mesh_table(study):
    """### Mesh convergence of the 45-degree bend."""
    rows = []
    for n in MESHES:
        kin = f"{study.kinematics_difference(n):.3e}" if n in PAPER_MESHES else "-"
        rows.append([str(n), show(study.tip[n], 6), f"{study.error(n):.3e}",
                     fmt_order(study.order(n)),
                     percent(relative_to_displacement(study.tip[n], SPECTRAL_TIP)), kin])
    text = wrap(
        "Spectral data, P = 600, REFERENCE.md's frame, relative kinematics; error = |tip - limit| "
        "/ |limit - tip0|, limit = Richardson extrapolation from 64/128 elements with the order "
        f"observed on 32/64/128 ({show(study.limit)}, order {study.limit_order:.4f}). The order "
        "in a row is observed from that mesh and the two coarser ones. The last column is the "
        "difference from the paper's kinematics (`formulation: {kinematics: paper}`) on the same "
        "mesh.")
    header = ["elements", "tip (x, y, z)", "error vs limit", "observed order", "vs spectral (B)",
              "relative - paper kinematics"]
    return "\n\n".join(["### Mesh convergence of the 45-degree bend", text,
                        common.table(header, rows)])


def elastica_table(elastica):
    """### Elastica mesh study."""
    rows = []
    for a in ELASTICA_ANGLES:
        for n in ELASTICA_MESHES:
            x = elastica.tip[(a, n)]
            rows.append([f"{a} deg", str(n), f"({x[0]:.8f}, {x[1]:.8f})",
                         f"{elastica.error(a, n):.3e}"])
        e = elastica.exact_tip(a)
        rows.append([f"{a} deg", "exact", f"({e[0]:.8f}, {e[1]:.8f})", "-"])
    text = wrap(
        "The cantilever column of L = EI = 1, EA = GA = 1e6, clamped at the base, under a tip "
        f"load inclined by beta = {ELASTICA_BETA} rad, {ELASTICA_STEPS} load steps, against the "
        "exact elastica of the inclined load (note 4). Its incomplete elliptic integrals are "
        "evaluated with Carlson's symmetric integrals R_F and R_D (duplication theorem, exact to "
        "round-off; B. C. Carlson, Numerical Algorithms 10, 1995); the test evaluates them "
        "independently (`elastica_test.cpp`).")
    return "\n\n".join(["### Elastica mesh study", text,
                        common.table(["tip angle", "elements", "tip (x, y)", "error / L"], rows)])


# ---- Fig. 3 ------------------------------------------------------------------------------------

def load_parameter(time):
    """k = P R^2 / EI at load factor TIME (k = 7.2 at P = 600)."""
    return time * BEND_LOAD * BEND_RADIUS ** 2 / BEND_EI


def displacement_history(result, to_reference):
    """[(k, (u_x, u_y, u_z))] of the tip in REFERENCE.md's frame, in load order."""
    tip0 = bend_tip0()
    out = []
    for row in result.history("tip"):
        x = (row["x"], row["y"], row["z"])
        if to_reference:
            x = paper_to_reference_frame(x)
        out.append((load_parameter(row["time"]), common.sub(x, tip0)))
    return out


def published_displacements():
    """[(k, source, (u_x, u_y, u_z))]: REFERENCE.md 1 as displacements from the initial tip."""
    tip0 = bend_tip0()
    out = [(load_parameter(load / BEND_LOAD), source, common.sub(x, tip0))
           for load, source, x in PUBLISHED_TIPS]
    out.append((load_parameter(1.0), SPECTRAL_SOURCE, common.sub(SPECTRAL_TIP, tip0)))
    return out


COMPONENT_LABELS = ("$u_x$: in plane, along x (root toward the centre)",
                    "$u_y$: in plane, along y (tangent at the root)",
                    "$u_z$: out of plane, along the load")
COLOURS = ("C0", "C1", "C2")
MARKERS = {BB: "s", SVQ: "o", SPECTRAL_SOURCE: "*"}
MARKER_SIZES = {BB: 7, SVQ: 7, SPECTRAL_SOURCE: 11}
MARKER_LABELS = {BB: BB, SVQ: SVQ, SPECTRAL_SOURCE: "spectral element (B), shear factor 5/6 data"}


def fig3_figure(ctx, example, spectral):
    """Draws the tip displacement against k, both runs and the published points, into
    figures/verification/bend45_fig3.png; returns the markdown link target."""
    plt = common.pyplot()
    from matplotlib.lines import Line2D
    path, link = ctx.figure("bend45_fig3")
    fig, ax = plt.subplots(figsize=(8.0, 5.6))
    for history, style in ((example, "-"), (spectral, "--")):
        ks = [k for k, _ in history]
        for c, colour in enumerate(COLOURS):
            ax.plot(ks, [u[c] for _, u in history], style, color=colour, linewidth=1.5)
    for k, source, u in published_displacements():
        for c, colour in enumerate(COLOURS):
            ax.plot([k], [u[c]], MARKERS[source], color=colour, markersize=MARKER_SIZES[source],
                    markerfacecolor="none", markeredgewidth=1.3, zorder=3)
    handles = [Line2D([], [], color=colour, label=label)
               for colour, label in zip(COLOURS, COMPONENT_LABELS)]
    handles.append(Line2D([], [], color="k", linestyle="-",
                          label="flexdyn, 9 elements, paper data (examples/bend45.yaml)"))
    handles.append(Line2D([], [], color="k", linestyle="--",
                          label="flexdyn, 128 elements, spectral data"))
    handles += [Line2D([], [], color="k", marker=MARKERS[s], linestyle="none",
                       markersize=MARKER_SIZES[s], markerfacecolor="none", label=MARKER_LABELS[s])
                for s in (BB, SVQ, SPECTRAL_SOURCE)]
    ax.legend(handles=handles, loc="center right", bbox_to_anchor=(0.995, 0.47), fontsize=8.5,
              framealpha=0.95)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.set_xlim(0.0, 7.5)
    ax.set_xlabel("load parameter $k = P R^2 / EI$")
    ax.set_ylabel("tip displacement")
    ax.set_title("45-degree bend under an out-of-plane tip load (REFERENCE.md's frame)")
    ax.grid(True, linewidth=0.5, alpha=0.5)
    fig.tight_layout()
    common.save_figure(fig, path)
    return link


def fig3_rows(example, spectral):
    """Table rows every FIG3_TABLE_EVERY steps: k, P, both runs, the published values at k."""
    published = published_displacements()
    rows = []
    for i in range(FIG3_TABLE_EVERY, len(example), FIG3_TABLE_EVERY):
        (k, u), (k_spectral, u_spectral) = example[i], spectral[i]
        if abs(k - k_spectral) > 1e-12:
            raise common.CaseFailure("Fig. 3: the two runs have different load steps")
        refs = [f"{s}: {show(v, 2)}" for kp, s, v in published if abs(kp - k) < 1e-9]
        rows.append([f"{k:.1f}", f"{k / load_parameter(1.0) * BEND_LOAD:.0f}", show(u),
                     show(u_spectral), "; ".join(refs) if refs else "-"])
    return rows


def fig3_section(ctx, r):
    """### The paper's Fig. 3: load-deflection of the 45-degree bend."""
    example = displacement_history(r["fig3_example"], to_reference=True)
    spectral = displacement_history(r["fig3_spectral"], to_reference=False)
    link = fig3_figure(ctx, example, spectral)
    k_max = load_parameter(1.0)
    text = wrap(
        "The paper's Example 1 and its Fig. 3: the tip displacement of the 45-degree bend against "
        f"the load parameter k = P R^2 / EI, from 0 to {k_max:.1f} (P = {BEND_LOAD:.0f}). Solid "
        "curves: `examples/bend45.yaml` (the paper's 9 elements and section data) with only "
        f"`steps:` changed to {FIG3_STEPS} (k in steps of {k_max / FIG3_STEPS:.1f}); dashed: 128 "
        "elements with the spectral element's section data (shear factor 5/6, GJ = 8.3333e5), "
        f"{FIG3_STEPS} steps. The components are in REFERENCE.md's frame: u_x in the plane of the "
        "arc along the x axis (from the root toward the arc's centre; negative, the tip moves "
        "away from it), u_y in the plane along the arc's tangent at the root, u_z out of the "
        "plane along the load (the example's y and z exchanged). The markers are the published "
        "values of REFERENCE.md 1 less the initial tip "
        f"{show(bend_tip0())}: Bathe & Bolourchi 1979 and Simo & Vu-Quoc 1986 at P = 300 and 600 "
        f"(k = {load_parameter(0.5):.1f} and {k_max:.1f}), and the spectral element at "
        f"k = {k_max:.1f}, whose section data differ from the paper's (compare it with the dashed "
        "curves). The paper compares its curves with those of Surana & Sorem (1989), which are "
        "not in REFERENCE.md; this page does not digitise the paper's figure, so they are not "
        "shown.")
    header = ["k", "P", "flexdyn, 9 elements, paper data (u_x, u_y, u_z)",
              "flexdyn, 128 elements, spectral data", "published (u_x, u_y, u_z)"]
    return "\n\n".join([
        "### The paper's Fig. 3: load-deflection of the 45-degree bend",
        text,
        "![45-degree bend: tip displacement against k = P R^2 / EI, flexdyn and the published "
        f"values]({link})",
        common.table(header, fig3_rows(example, spectral)),
    ])


# ---- Notes -------------------------------------------------------------------------------------

def note_bathe_bolourchi(r):
    by = {(load, source): x for load, source, x in PUBLISHED_TIPS}
    errors = {(load, source): relative_to_displacement(example_tip(r["example"], load / BEND_LOAD),
                                                       x)
              for load, source, x in PUBLISHED_TIPS}
    others = [e for key, e in errors.items() if key != (300.0, BB)]
    publications_300 = relative_to_displacement(by[(300.0, BB)], by[(300.0, SVQ)])
    publications_600 = relative_to_displacement(by[(600.0, BB)], by[(600.0, SVQ)])
    ex300 = example_tip(r["example"], 300.0 / BEND_LOAD)
    far = (common.distance(ex300, by[(300.0, BB)]) >
           common.distance(by[(300.0, SVQ)], by[(300.0, BB)]))
    side = "on the far side of" if far else "nearer Bathe & Bolourchi than"
    return (
        f"**Bathe & Bolourchi at P = 300.** The nine-element example is "
        f"{percent(errors[(300.0, BB)], 1)} of the tip displacement away from Bathe & Bolourchi's "
        f"{show(by[(300.0, BB)], 1)}, beyond the {percent(PUBLISHED_TOLERANCE, 1)} at which the "
        f"other three published values are checked (`kPublishedTolerance` in `bend45_test.cpp`; "
        f"they are {percent(min(others))} to {percent(max(others))} away). That value is itself "
        f"{percent(publications_300, 1)} away from Simo & Vu-Quoc's at the same load, while the "
        f"two publications agree to {percent(publications_600, 1)} at P = 600; flexdyn lies {side} "
        f"Simo & Vu-Quoc ({percent(errors[(300.0, SVQ)], 1)} from it). Both publications used "
        "their own discretisations (Simo & Vu-Quoc: 8 linear elements) and are read to about 3 "
        "figures; the example uses the paper's data (GA = G A, GJ = 7.03e5). The tolerance was "
        "not widened: the comparison is reported here, not asserted.")


def note_spectral(study):
    estimate, distance = study.estimate_64()
    orders = ", ".join(f"{study.order(n):.3f}" for n in MESHES[2:])
    return (
        "**Spectral result.** Converged two-node meshes land "
        f"{percent(relative_to_displacement(study.limit, SPECTRAL_TIP))} of the tip displacement "
        "from the spectral element's value, as REFERENCE.md anticipates; the check against it is "
        f"at {percent(SPECTRAL_TOLERANCE, 0)} (`kSpectralTolerance`), and the mesh study carries "
        f"the tight checks: observed order {orders} (one-point Gauss rule, O(h^2)); the "
        f"64-element error estimated from the 16/32/64 meshes ({estimate:.3e}) matches its "
        f"distance to the limit extrapolated from 64/128 ({distance:.3e}), asserted within "
        f"Roache's safety factor {GCI_SAFETY_FACTOR} "
        "(`Bend45.ConvergesAtSecondOrderTowardTheSpectralResult`).")


def note_kinematics(study):
    d = [study.kinematics_difference(n) for n in PAPER_MESHES]
    reductions = [d[i] / d[i + 1] for i in range(len(d) - 1)]
    limits = study.limits_16_32_64()
    gap = common.distance(limits["relative"][0], limits["paper"][0])
    n = PAPER_MESHES[-1]
    return (
        f"**Both kinematics.** `kinematics: paper` and `relative` differ by {d[0]:.1e} "
        f"({PAPER_MESHES[0]} elements) down to {d[-1]:.1e} ({n} elements), a factor "
        f"{min(reductions):.1f} to {max(reductions):.1f} per halving, and their limits "
        f"extrapolated from 16/32/64 elements agree to {gap:.1e}, far inside their extrapolation "
        f"error estimates ({limits['relative'][1]:.1e} relative, {limits['paper'][1]:.1e} paper; "
        "`Bend45.PaperAndRelativeKinematicsConvergeToTheSameLimit`). At "
        f"{n} elements they take {study.iterations[n]} (relative) and "
        f"{study.paper_iterations[n]} (paper) Newton iterations; the paper's kinematics costs "
        "more per iteration, its tangent being a nested automatic Hessian (docs/performance.md).")


def note_elastica(r, elastica):
    lateral = {(p, s): tip(r[axial_name(p, s)])[1] for p, s in AXIAL_CASES}
    orders = [o for a in ELASTICA_ANGLES for o in elastica.orders(a)]
    stretch = [elastica.load(a) / ELASTICA_EA for a in ELASTICA_ANGLES]
    stretch_share = [s / elastica.error(a, 32) for s, a in zip(stretch, ELASTICA_ANGLES)]
    remainders = [elastica.richardson_remainder(a) for a in ELASTICA_ANGLES]
    removed = [1 - x / elastica.error(a, 32) for x, a in zip(remainders, ELASTICA_ANGLES)]
    gci = [elastica.gci_ratio(a) for a in ELASTICA_ANGLES]

    def both(values):
        return " and ".join(values)

    def branch(p, s):
        y = lateral[(p, s)]
        return f"y = {sci(y)} L" if abs(y) < 0.1 else f"y = {y:.2f} L (the bent branch)"

    return (
        f"**Elastica: picking the branch.** With an axial load of {AXIAL_OVERLOAD} P_cr "
        "(P_cr = pi^2 EI / (4 L^2), 32 elements) and a lateral perturbation of 1e-4 P, Newton "
        "stays on the near-straight, unstable branch past the buckling load: the tip ends at "
        f"{branch(1e-4, 20)} with 20 load steps and {branch(1e-4, 50)} with 50; with 1e-3 P at "
        f"{branch(1e-3, 20)} with 20 steps and {branch(1e-3, 50)} with 50. The test inclines the "
        f"load by beta = {ELASTICA_BETA} rad instead (lateral part P sin beta) and compares with "
        "the *exact* elastica of the inclined load (incomplete elliptic integrals: lambda L = "
        "K(k) - F(phi0, k), sin phi0 = sin(beta/2) / k; the formulas are in `elastica_test.cpp`), "
        "so the perturbation costs no accuracy; for beta = 0 they are the textbook lambda L = "
        "K(k), tip 2k/lambda across and 2E(k)/lambda - L along. EA = GA = 1e6 EI/L^2 keeps "
        f"extensibility small: P/EA = {both(sci(s) + ' L' for s in stretch)} at "
        f"{both(str(a) for a in ELASTICA_ANGLES)} degrees, "
        f"{both(percent(f) for f in stretch_share)} of the 32-element errors. The error falls as "
        f"h^2 (orders {min(orders):.2f} to {max(orders):.2f}), the 32-element error is "
        f"{both(f'{g:.2f}' for g in gci)} times its Richardson estimate |x32 - x16| / 3 (the test "
        f"allows {GCI_SAFETY_FACTOR}), and Richardson extrapolation from 16/32 removes "
        f"{both(percent(x, 1) for x in removed)} of it (what remains, "
        f"{both(sci(x) + ' L' for x in remainders)}, is the higher-order and P/EA part).")


def note_cantilever(r):
    tips = {n: cantilever_tip(r[f"cant{n}"]) for n in CANTILEVER_MESHES}
    deflection_error = max(abs(tips[n][0] / cantilever_exact(n)[1] - 1) for n in tips)
    rotation_error = max(abs(tips[n][1] / cantilever_exact(n)[2] - 1) for n in tips)
    w8, w16, w32 = (tips[n][0] for n in (8, 16, 32))
    order = math.log2((w16 - w8) / (w32 - w16))
    theta_squared = cantilever_exact(1)[2] ** 2
    meshes = ", ".join(str(n) for n in CANTILEVER_MESHES)
    return (
        "**Linear cantilever: the exact discrete answer.** The structure is statically "
        "determinate, so one-point elements carry the exact shear force and the exact moment at "
        "their midpoints; the nodal rotations are then exact and the tip deflection is "
        "Timoshenko's less the trapezoidal-rule error of the rotation integral: w_tip(n) = "
        "P L^3/(3 EI) + P L/(GA) - P L^3/(12 EI n^2) (derivation in "
        f"`linear_cantilever_test.cpp`). flexdyn matches it to {sci(deflection_error)} for every "
        f"n ({meshes}; the geometric nonlinearity of the small load, theta^2 = "
        f"{sci(theta_squared)}, is the remainder), the tip rotation P L^2/(2 EI) to "
        f"{sci(rotation_error)}, and the order observed on 8/16/32 elements is {order:.8f}.")


def note_levenberg_marquardt(r):
    stiffness = [(ea / ROLL_EI, r[f"roll_lm_ea{ea:.0f}"]) for ea in (1.0e2, 1.0e3, 1.0e4)]
    counts = ", ".join(str(res.stat("iterations")) for _, res in stiffness)
    ratios = ", ".join(f"{ratio:.0f}" for ratio, _ in stiffness)
    stiffness_cuts = sum(res.stat("step_cuts") for _, res in stiffness)
    lm, default = r["lm_rod"], r["lm_default"]
    steps = lm.stat("steps")
    two = r["roll_lm_steps2"]
    more = [r[f"roll_lm_steps{s}"] for s in (3, 4, 8)]
    more_cuts = sum(res.stat("step_cuts") for res in more)
    same = max(largest_node_distance(r["nine"], r["lm_rod"]),
               largest_node_distance(r["lm_eul"], r["lm_rod"])) / BEND_RADIUS
    return (
        "**Levenberg-Marquardt cost.** LM takes the exact Jacobian and judges its steps by the "
        "length of the Newton correction, not by |r|^2, whose value a good step of a rotating stiff "
        "beam raises by orders of magnitude (docs/statics.md): its iteration count follows "
        "Newton's and does not grow with the stiffness ratio (roll-up, 1 turn, 10 elements, 8 "
        f"steps, `max_iterations: 3000`: {counts} iterations at EA L^2/EI = {ratios}, "
        f"{plural(stiffness_cuts, 'step cut')}; 125, 492 and 3085 before that change). On the bend "
        f"(EA R^2/EI = {ratio_text(BEND_EA * BEND_RADIUS ** 2 / BEND_EI)}, 9 elements, {steps} "
        f"steps) it needs {lm.stat('iterations') / steps:.0f} iterations per load step on average: "
        f"with `max_iterations: 3000` {lm.stat('iterations')} iterations and "
        f"{plural(lm.stat('step_cuts'), 'step cut')}, with the default `max_iterations: 100` "
        f"{default.stat('iterations')} iterations and "
        f"{plural(default.stat('step_cuts'), 'step cut')}. "
        "An LM increment must not turn a node by about 180 degrees (the rotation parameters are "
        "re-based per increment, docs/statics.md), so a full turn needs at least 3 load steps: "
        f"the 1-turn roll-up (10 elements, EA L^2/EI = 50) takes {two.stat('iterations')} "
        f"iterations and {plural(two.stat('step_cuts'), 'step cut')} in 2 steps, and "
        + ", ".join(str(res.stat("iterations")) for res in more)
        + f" iterations in 3, 4 and 8 steps ({plural(more_cuts, 'step cut')}). Newton and LM, and "
        f"both parameter kinds, give the same bend to {sci(same)} R.")


def note_paper_limit(r):
    run = r["rollup_paper"]
    last = run.times()[-1]
    x = tip(run, last)
    return (
        "**Paper kinematics past 170 degrees.** The paper's kinematics interpolates total "
        "Rodrigues vectors, infinite at 180 degrees; an increment that turns any node beyond 170 "
        "degrees from its initial orientation fails with a message naming the node and the angle "
        "(docs/statics.md). The roll-up with `kinematics: paper` (1 turn, 10 elements, 4 steps, "
        f"Newton, EA L^2/EI = 5000) exits {run.returncode} with `\"status\": "
        f"\"{run.stat('status')}\"` after {plural(run.stat('steps'), 'converged load step')} "
        f"(kept in the results: tip at ({x[0]:.4f}, {x[1]:.4f}) at load factor {last}) with the "
        f"message \"{run.stat('message')}\" "
        "(`StaticSolvers.PaperKinematicsStopsAtItsRotationLimit`).")


def note_reactions(r, loads):
    force, moment, steps = largest_imbalance(r["frame"], loads)
    paper_force, paper_moment, _ = largest_imbalance(r["frame_paper"], loads)
    return (
        "**Reactions.** The sum of the reactions and the applied loads (forces, and moments about "
        "the origin with the deformed lever arms; the follower load turned by the node's Euler "
        f"parameters from `nodes.csv`) vanishes to {sci(force)} (forces) and {sci(moment)} "
        f"(moments) of the loads at every step (the largest over the {steps} steps, as "
        "`Reactions.BalanceTheLoadsOfADeformed3DFrame` takes it; the table shows the last step). "
        f"With `kinematics: paper` the forces balance equally well ({sci(paper_force)}) but the "
        f"moments only to {sci(paper_moment)}: the paper's interpolated strains are not "
        "objective and an element's internal forces carry a net moment (docs/statics.md; "
        "`Reactions.PaperKinematicsBalancesTheForces`).")


def note_frame_invariance(r):
    q = turn_matrix()
    kinds = ("relative", "paper")
    tips = [turned_tip_error(r[f"plain9_{k}"], r[f"turned_{k}"], q) for k in kinds]
    turns = [turned_rotation_error(r[f"plain9_{k}"], r[f"turned_{k}"], q) for k in kinds]
    return (
        f"**Frame invariance.** The bend turned by Q (axis (1, -2, 3), {TURN_ANGLE} rad: "
        "positions, arc centre, load and e2; 9 elements, spectral data) gives Q times the tip to "
        f"{sci(tips[0])} relative ({sci(tips[1])} with `kinematics: paper`), and Q (R R0^T) Q^T "
        f"for the rotations of the tip and of node bend/4 to {sci(turns[0])} ({sci(turns[1])} "
        "with the paper's kinematics; `Bend45.TurnedModelGivesTheTurnedAnswer`).")


def notes_section(r, study, elastica, loads):
    """### Notes."""
    notes = [note_bathe_bolourchi(r), note_spectral(study), note_kinematics(study),
             note_elastica(r, elastica), note_cantilever(r), note_levenberg_marquardt(r),
             note_paper_limit(r), note_reactions(r, loads), note_frame_invariance(r)]
    items = [wrap(f"{i}. {note}", " " * len(f"{i}. ")) for i, note in enumerate(notes, 1)]
    return "### Notes\n\n" + "\n".join(items)


# ---- Tests -------------------------------------------------------------------------------------

# (case, test file, suite, test name or "*", remark); file relative to tests/
TEST_MAP = (
    ("45-degree bend, mesh study and spectral result", "verification/bend45_test.cpp", "Bend45",
     "ConvergesAtSecondOrderTowardTheSpectralResult", ""),
    ("bend, paper vs relative kinematics", "verification/bend45_test.cpp", "Bend45",
     "PaperAndRelativeKinematicsConvergeToTheSameLimit", ""),
    ("bend, 9-element example vs published values (the points of Fig. 3)",
     "verification/bend45_test.cpp", "Bend45", "NineElementExampleMatchesPublishedValues",
     " (Bathe & Bolourchi at P = 300 is reported, not asserted: note 1)"),
    ("the example as shipped, against Bathe & Bolourchi at P = 600",
     "examples/examples_test.cpp", "Examples", "Bend45MatchesBatheBolourchi", ""),
    ("Newton vs Levenberg-Marquardt, Rodrigues vs Euler", "verification/bend45_test.cpp",
     "Bend45", "NewtonAndLevenbergMarquardtAndBothParametersAgree", ""),
    ("frame invariance", "verification/bend45_test.cpp", "Bend45",
     "TurnedModelGivesTheTurnedAnswer", ""),
    ("roll-up (end moment), n turns", "verification/roll_up_test.cpp", "RollUp", "*", ""),
    ("paper kinematics stops past 170 degrees", "solvers/static_solver_test.cpp",
     "StaticSolvers", "PaperKinematicsStopsAtItsRotationLimit", ""),
    ("linear Timoshenko cantilever", "verification/linear_cantilever_test.cpp",
     "LinearCantilever", "*", ""),
    ("post-buckled column, elastica", "verification/elastica_test.cpp", "Elastica", "*", ""),
    ("reactions in equilibrium", "verification/reactions_test.cpp", "Reactions", "*",
     " (model `models/frame3d.yaml`)"),
    ("command line, result files, exit codes", "app/cli_test.cpp", "Cli", "*", ""),
)


def check_test_exists(ctx, path, suite, name):
    """Raises CaseFailure unless tests/PATH defines TEST(SUITE, NAME) (any name for '*')."""
    text = ctx.read_repo_file("tests/" + path)
    pattern = rf"TEST(_F)?\(\s*{suite}\s*,\s*" + (r"\w+" if name == "*" else re.escape(name))
    if not re.search(pattern + r"\s*\)", text):
        raise common.CaseFailure(f"tests/{path}: no test {suite}.{name}")


def tests_section(ctx):
    """### Static cases and their tests."""
    rows = []
    shown = set()
    for case, path, suite, name, remark in TEST_MAP:
        check_test_exists(ctx, path, suite, name)
        location = path[len("verification/"):] if path.startswith("verification/") else \
            "tests/" + path
        test = f"`{suite}.{name}`"
        cell = test if path in shown else f"`{location}`: {test}"
        shown.add(path)
        rows.append([case, cell + remark])
    return "\n\n".join([
        "### Static cases and their tests",
        wrap("The same cases, with named tolerances and the reasons for their sizes, are these "
             "tests (ctest runs them):"),
        common.table(["case", "test (tests/verification unless noted)"], rows),
    ])


# ------------------------------------------------------------------------------------------------

def sections(ctx):
    """The markdown of the static half of docs/verification.md (headings from ###)."""
    r = run_cases(ctx)
    study = BendMeshStudy(r)
    elastica = ElasticaStudy(r)
    loads = frame_loads(ctx.read_repo_file(FRAME_MODEL))
    parts = [results_table(r, study, elastica, loads), mesh_table(study),
             elastica_table(elastica), fig3_section(ctx, r),
             notes_section(r, study, elastica, loads), tests_section(ctx)]
    return "\n\n".join(parts) + "\n"
