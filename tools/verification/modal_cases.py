"""The linearized analyses' part of tools/verification_report (`type: modal`, `type: buckling`):
natural frequencies of beams against Timoshenko beam theory, the pre-stressed beam, Euler's
buckling loads, lateral-torsional buckling, the rotating cantilever against Wright et al. (1982)
and the modal frequency against the spectrum of a dynamic run. `sections(ctx)` returns markdown
with headings from `###` (the driver writes `## Linearized analyses`).

The models are those of tests/verification/modal_*_test.cpp: the files of
tests/verification/models_modal/ (the mesh or the method replaced where the tests replace them)
and the models the tests write as text, written here with the same numbers. The references are
computed here as in the tests, independently of flexdyn: Huang's frequency equation and the
transfer matrix of Timoshenko's beam, Chebyshev collocation of the rotating beam.
"""

import math

import numpy

import common
import dynamic_cases
from static_cases import wrap

PREFIX = "modal_"
MODELS = "tests/verification/models_modal/"

# Steel, shear factor 0.9 (modal_beam_frequency_test.cpp)
E, NU, RHO, SHEAR_FACTOR = 2.1e11, 0.3, 7850.0, 0.9
CLAMPED_FREE_BETA_L = (1.875104, 4.694091, 7.854757, 10.995541)
FREE_FREE_BETA_L = (4.730041, 7.853205, 10.995608)
SLENDER_RADIUS, STOCKY_RADIUS, LENGTH = 0.01, 0.1, 1.0
SLENDER_MESHES = (10, 20, 40, 80)
STOCKY_MESHES = (20, 40, 80)
FREE_MESHES = (20, 40, 80)
# Tolerances of the tests (their reasons are in the tests)
ORDER_BAND = (1.8, 2.2)               # kOrderLow, kOrderHigh
RICHARDSON_SAFETY = 1.25              # kRichardsonSafety, modal_beam_frequency_test.cpp
# The unit column (modal_buckling_test.cpp)
EULER_LOAD = math.pi ** 2
TAN_ROOT = 4.4934094579090642
PRESTRESS_ELEMENTS = 40
LOAD_RATIOS = (-0.8, -0.4, 0.0, 0.4, 0.8)
COLUMN_MESHES = (10, 20, 40)
EULER_TOLERANCE = 2e-4                # kEulerTolerance
LINEARITY = 1e-4                      # kLinearity
NONLINEAR_ELEMENTS = 20
LTB_MESHES = (10, 20, 40)
LTB_GAMMA = 4.0126
LTB_TOLERANCE = 2e-4                  # kLtbTolerance
SHALLOW_TOLERANCE = 1.5 * 2.1e-3      # kShallowTolerance
# Rotating cantilever (modal_rotating_beam_test.cpp)
WRIGHT = (3.5160, 3.6816, 4.1373, 4.7973, 5.5850, 6.4495, 7.3604, 8.2996, 9.2568, 10.2257,
          11.2023, 12.1843, 13.1702)
ROTATING_MESHES = (40, 80, 160)
COLLOCATION = 24
ROTATING_TOLERANCE = 1e-4             # kLimitTolerance
SOFTENING_TOLERANCE = 1e-4            # kSofteningTolerance
# Pulse cantilever (modal_dynamic_spectrum_test.cpp)
PULSE_END = 0.002
PEAK_IN_BINS = 0.01


# ------------------------------------------------------------------------------------------------
# References

def steel_circle(radius, length):
    """(EI, kGA, rhoA, rhoI, L) of a solid steel circle."""
    a, i = math.pi * radius ** 2, math.pi * radius ** 4 / 4
    return (E * i, SHEAR_FACTOR * E / (2 * (1 + NU)) * a, RHO * a, RHO * i, length)


def euler_bernoulli(beam, beta_l):
    ei, _, rho_a, _, length = beam
    return beta_l ** 2 * math.sqrt(ei / (rho_a * length ** 4)) / (2 * math.pi)


def dimensionless(beam, omega):
    """b^2 = rhoA L^4 omega^2 / EI, r^2 = rhoI / (rhoA L^2), s^2 = EI / (kGA L^2)."""
    ei, kga, rho_a, rho_i, length = beam
    return (rho_a * length ** 4 * omega ** 2 / ei, rho_i / (rho_a * length ** 2),
            ei / (kga * length ** 2))


def huang_clamped_free(beam, omega):
    """Huang (1961), clamped-free Timoshenko beam:
    2 + [b^2 (r^2 - s^2)^2 + 2] cosh(b alpha) cos(b beta)
      - b (r^2 + s^2) / sqrt(1 - b^2 r^2 s^2) sinh(b alpha) sin(b beta) = 0."""
    b2, r2, s2 = dimensionless(beam, omega)
    b = math.sqrt(b2)
    root = math.sqrt((r2 - s2) ** 2 + 4 / b2)
    alpha, beta = math.sqrt((root - r2 - s2) / 2), math.sqrt((root + r2 + s2) / 2)
    return (2 + (b2 * (r2 - s2) ** 2 + 2) * math.cosh(b * alpha) * math.cos(b * beta)
            - b * (r2 + s2) / math.sqrt(1 - b2 * r2 * s2) * math.sinh(b * alpha)
            * math.sin(b * beta))


def expm(a):
    """exp(A) by scaling and squaring of the Taylor series (30 terms after scaling to norm
    below 1/2: truncation ~1e-40)."""
    norm = numpy.abs(a).sum(axis=1).max()
    squarings = max(0, int(math.ceil(math.log2(norm / 0.5)))) if norm > 0.5 else 0
    a = a / 2.0 ** squarings
    result, term = numpy.eye(len(a)), numpy.eye(len(a))
    for k in range(1, 30):
        term = term @ a / k
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


def free_free_determinant(beam, omega):
    """Timoshenko's beam as y' = A y in xi = x / L, y = (w / L, psi, M L / EI, Q L^2 / EI)
    (modal_beam_frequency_test.cpp): free ends M = Q = 0 at both ends."""
    b2, r2, s2 = dimensionless(beam, omega)
    a = numpy.array([[0, 1, 0, s2], [0, 0, 1, 0], [0, -b2 * r2, 0, -1], [-b2, 0, 0, 0.0]])
    t = expm(a)
    return t[2, 0] * t[3, 1] - t[2, 1] * t[3, 0]


def roots(f, omega_1, count, omega_low, grid=400):
    """The first COUNT sign changes of f above OMEGA_LOW on a grid of OMEGA_1 / GRID, bisected;
    as frequencies (Hz)."""
    out, step = [], omega_1 / grid
    a, fa = omega_low, f(omega_low)
    k = 1
    while len(out) < count and k < 1000 * grid:
        b = omega_low + k * step
        fb = f(b)
        if (fa < 0) != (fb < 0):
            lo, hi, flo = a, b, fa
            for _ in range(200):
                if hi - lo <= 1e-15 * hi:
                    break
                mid = (lo + hi) / 2
                fm = f(mid)
                if (fm < 0) == (flo < 0):
                    lo, flo = mid, fm
                else:
                    hi = mid
            out.append((lo + hi) / 2 / (2 * math.pi))
        a, fa = b, fb
        k += 1
    return out


def timoshenko_clamped_free(beam, count):
    w1 = 2 * math.pi * euler_bernoulli(beam, CLAMPED_FREE_BETA_L[0])
    return roots(lambda w: huang_clamped_free(beam, w), w1, count, 0.01 * w1)


def timoshenko_free_free(beam, count):
    w1 = 2 * math.pi * euler_bernoulli(beam, CLAMPED_FREE_BETA_L[0])
    return roots(lambda w: free_free_determinant(beam, w), w1, count, 0.5 * w1)


def chebyshev_flapwise(lam, n=COLLOCATION):
    """Lowest omega of (w'''')  - (T w')' = omega^2 w, T = lam^2 (1 - x^2) / 2, clamped-free on
    [0, 1], by Chebyshev collocation with the boundary values eliminated (the test's method)."""
    x = numpy.cos(numpy.pi * numpy.arange(n + 1) / n)
    c = numpy.array([2.0] + [1.0] * (n - 1) + [2.0]) * (-1.0) ** numpy.arange(n + 1)
    dx = x[:, None] - x[None, :] + numpy.eye(n + 1)
    d = numpy.outer(c, 1 / c) / dx
    d -= numpy.diag(d.sum(axis=1))
    d *= 2.0
    xi = (x + 1) / 2
    d2 = d @ d
    d3 = d2 @ d
    op = d3 @ d - d @ numpy.diag(lam ** 2 * (1 - xi ** 2) / 2) @ d
    bc = numpy.vstack([numpy.eye(n + 1)[n], d[n], d2[0], d3[0]])
    boundary = [0, 1, n - 1, n]
    interior = list(range(2, n - 1))
    elim = -numpy.linalg.solve(bc[:, boundary], bc[:, interior])
    reduced = op[numpy.ix_(interior, interior)] + op[numpy.ix_(interior, boundary)] @ elim
    ev = numpy.linalg.eigvals(reduced)
    ev = [e.real for e in ev if e.real > 0 and abs(e.imag) < 1e-8 * abs(e)]
    return math.sqrt(min(ev))


# ------------------------------------------------------------------------------------------------
# Models

def beam_yaml(radius, elements, modes, clamped, planar):
    """modal_beam_frequency_test.cpp's beam_yaml: the steel beam along x, L = 1."""
    lines = [f"title: steel beam r = {radius!r}, {elements} elements",
             f"analysis: {{type: modal, modes: {modes}}}",
             "formulation: {rotary_inertia: section}",
             "sections:", "  - id: rod", f"    material: {{E: {E!r}, nu: {NU!r}, rho: {RHO!r}}}",
             f"    shape: {{circle: {{radius: {radius!r}}}}}",
             f"    shear_factor: {SHEAR_FACTOR!r}",
             "nodes:", "  - {id: root, position: [0, 0, 0]}",
             f"  - {{id: tip, position: [{LENGTH!r}, 0, 0]}}",
             f"members:\n  - {{id: m, section: rod, from: root, to: tip, elements: {elements}}}"]
    if clamped:
        lines.append("supports:\n  - {node: root, fix: all}")
    if planar:
        lines += [f"  - {{node: m/{k}, fix: [ux, uy, rx, rz]}}" for k in range(1, elements)]
        lines.append("  - {node: tip, fix: [ux, uy, rx, rz]}")
    return "\n".join(lines + ["output: {vtk: false}"]) + "\n"


COLUMN_ENDS = {  # name: (fix at a, fix at b), modal_buckling_test.cpp
    "pinned-pinned": ("[ux, uy, uz, rx]", "[uy, uz]"),
    "clamped-free": ("all", None),
    "clamped-clamped": ("all", "[uy, uz, rx, ry, rz]"),
    "clamped-pinned": ("all", "[uy, uz]"),
}
COLUMN_REFERENCE = {
    "pinned-pinned": (EULER_LOAD, "pi^2 EI / L^2"),
    "clamped-free": (EULER_LOAD / 4, "pi^2 EI / (4 L^2)"),
    "clamped-clamped": (4 * EULER_LOAD, "4 pi^2 EI / L^2"),
    "clamped-pinned": (TAN_ROOT ** 2, "x^2 EI / L^2, tan x = x (2.0457 pi^2 EI / L^2)"),
}


def column_yaml(analysis, ends, elements, force):
    a, b = COLUMN_ENDS[ends]
    text = (f"analysis: {analysis}\nformulation: {{rotary_inertia: section}}\n"
            "sections:\n  - {id: s, EA: 1.0e6, GA2: 1.0e6, GA3: 1.0e6, GJ: 1.0, EI2: 1.0, "
            "EI3: 2.0, rhoA: 1.0, rhoJ: 2.0e-6, rhoI2: 1.0e-6, rhoI3: 1.0e-6}\n"
            "nodes:\n  - {id: a, position: [0, 0, 0]}\n  - {id: b, position: [1, 0, 0]}\n"
            f"members:\n  - {{id: m, section: s, from: a, to: b, elements: {elements}}}\n"
            f"supports:\n  - {{node: a, fix: {a}}}\n")
    if b:
        text += f"  - {{node: b, fix: {b}}}\n"
    if force:
        text += f"loads:\n  - {{node: b, force: [{float(force)!r}, 0, 0]}}\n"
    return text + "output: {vtk: false}\n"


def replaced(text, old, new):
    if old not in text:
        raise common.CaseFailure(f"a models_modal file has no '{old}'")
    return text.replace(old, new, 1)


def models(ctx):
    out = {}
    for n in SLENDER_MESHES:
        out[f"slender_{n}"] = beam_yaml(SLENDER_RADIUS, n, 8, True, False)
    for n in STOCKY_MESHES:
        out[f"stocky_{n}"] = beam_yaml(STOCKY_RADIUS, n, 4, True, True)
    for n in FREE_MESHES:
        out[f"free_{n}"] = beam_yaml(SLENDER_RADIUS, n, 12, False, False)
    for k, ratio in enumerate(LOAD_RATIOS):
        out[f"prestress_{k}"] = column_yaml("{type: modal, modes: 1, about: static, steps: 1}",
                                            "pinned-pinned", PRESTRESS_ELEMENTS,
                                            ratio * EULER_LOAD)
    for ends in COLUMN_ENDS:
        for n in COLUMN_MESHES:
            out[f"column_{ends}_{n}"] = column_yaml("{type: buckling, modes: 2, method: linear}",
                                                    ends, n, -1.0)
    out["column_nonlinear"] = column_yaml("{type: buckling, modes: 2, method: nonlinear}",
                                          "clamped-free", NONLINEAR_ELEMENTS, -1.0)
    deep = ctx.read_repo_file(MODELS + "ltb_deep_cantilever.yaml")
    for n in LTB_MESHES:
        out[f"ltb_{n}"] = replaced(deep, "elements: 20", f"elements: {n}")
    out["ltb_nonlinear"] = replaced(deep, "method: linear}", "method: nonlinear}")
    shallow = ctx.read_repo_file(MODELS + "ltb_shallow_cantilever.yaml")
    out["ltb_shallow"] = shallow
    out["ltb_shallow_nonlinear"] = replaced(shallow, "method: linear}", "method: nonlinear}")
    rotating = ctx.read_repo_file(MODELS + "rotating_cantilever.yaml")
    for n in ROTATING_MESHES:
        out[f"rotating_{n}"] = replaced(rotating, "elements: 40", f"elements: {n}")
    for name in ("pulse_cantilever_modal", "pulse_cantilever_dynamic",
                 "light_rotary_inertia_cantilever"):
        out[name] = ctx.read_repo_file(MODELS + name + ".yaml")
    return out


# ------------------------------------------------------------------------------------------------
# Reading the runs

def column(result, name, **where):
    """The values of modes.csv column NAME in file order (rows matching WHERE)."""
    return [r[name] for r in result.table("modes")
            if all(r[k] == v for k, v in where.items())]


def pair_means(f):
    return [(a + b) / 2 for a, b in zip(f[0::2], f[1::2])]


def shape(result, mode, node, rate=0.0):
    for r in result.table("mode_shapes"):
        if r["mode"] == mode and r["node"] == node and r["rate"] == rate:
            return r
    raise common.CaseFailure(f"{result.name}: no shape of mode {mode} at {node}")


def lowest_positive(result):
    """(load factor, mode) of the least positive load factor."""
    rows = [r for r in result.table("modes") if r["load_factor"] > 0]
    best = min(rows, key=lambda r: r["load_factor"])
    return best["load_factor"], int(best["mode"])


def order_of(a, b, c):
    return math.log2((b - a) / (c - b))


def richardson(coarse, fine):
    return fine + (fine - coarse) / 3


# ------------------------------------------------------------------------------------------------
# Sections

def ok_text(ok):
    return dynamic_cases.verdict(ok)


def in_band(x):
    return ORDER_BAND[0] < x < ORDER_BAND[1]


def three_mesh_row(case, m, ref, reference_text, source, digits):
    """A table row of frequencies M on meshes n, 2n, 4n against REF: the observed order and the
    finest mesh within RICHARDSON_SAFETY x its Richardson error estimate (the tests' check)."""
    p = order_of(*m)
    bound = RICHARDSON_SAFETY * abs(m[2] - m[1]) / 3
    ok = in_band(p) and abs(m[2] - ref) < bound
    return [case, f"{m[2]:.{digits}f} Hz; order {p:.2f}", reference_text, source,
            f"{m[2] / ref - 1:.2e}; bound {bound / ref:.1e}" + ok_text(ok)]


def beam_rows(r):
    rows = []
    slender = steel_circle(SLENDER_RADIUS, LENGTH)
    ref = timoshenko_clamped_free(slender, 4)
    f = [pair_means(column(r[f"slender_{n}"], "frequency")) for n in SLENDER_MESHES]
    for mode in range(4):
        eb = euler_bernoulli(slender, CLAMPED_FREE_BETA_L[mode])
        m = [x[mode] for x in f]
        p_err = math.log2((m[2] - ref[mode]) / (m[3] - ref[mode]))
        p_diff = order_of(m[1], m[2], m[3])
        bound = RICHARDSON_SAFETY * abs(m[3] - m[2]) / 3
        ok = in_band(p_err) and in_band(p_diff) and abs(m[3] - ref[mode]) < bound
        rows.append([
            f"slender cantilever (steel, r = 0.01, L = 1), bending mode {mode + 1}, "
            f"{SLENDER_MESHES[-1]} elements",
            f"{m[3]:.4f} Hz; order {p_err:.2f} (errors 40/80), {p_diff:.2f} (differences "
            "20/40/80)",
            f"{ref[mode]:.4f} Hz Timoshenko (EB {eb:.4f}, beta L = {CLAMPED_FREE_BETA_L[mode]})",
            "Huang 1961 frequency equation",
            f"{m[3] / ref[mode] - 1:.2e}; bound {RICHARDSON_SAFETY:g} x Richardson "
            f"{bound / ref[mode]:.1e}; order in (1.8, 2.2)" + ok_text(ok)])
    stocky = steel_circle(STOCKY_RADIUS, LENGTH)
    ref = timoshenko_clamped_free(stocky, 4)
    f = [column(r[f"stocky_{n}"], "frequency") for n in STOCKY_MESHES]
    for mode in range(4):
        eb = euler_bernoulli(stocky, CLAMPED_FREE_BETA_L[mode])
        rows.append(three_mesh_row(
            f"stocky cantilever (L / d = 5, x-z bending), mode {mode + 1}, "
            f"{STOCKY_MESHES[-1]} elements", [x[mode] for x in f], ref[mode],
            f"{ref[mode]:.2f} Hz Timoshenko (EB {eb:.2f}: {ref[mode] / eb - 1:+.1%})",
            "Huang 1961 frequency equation", 2))
    ref = timoshenko_free_free(slender, 3)
    runs = [column(r[f"free_{n}"], "frequency") for n in FREE_MESHES]
    zeros = sum(1 for x in runs[-1][:6] if x == 0.0)
    rows.append([f"free-free slender beam, no supports, {FREE_MESHES[-1]} elements",
                 f"{zeros} modes with frequency exactly 0, then {runs[-1][6]:.4f} Hz",
                 "6 rigid-body modes", "MODEL_FORMAT.md",
                 "six zeros" + ok_text(zeros == 6 and all(x[6] > 0 for x in runs))])
    f = [pair_means(x[6:]) for x in runs]
    for mode in range(3):
        eb = euler_bernoulli(slender, FREE_FREE_BETA_L[mode])
        rows.append(three_mesh_row(
            f"free-free slender beam, bending mode {mode + 1}", [x[mode] for x in f], ref[mode],
            f"{ref[mode]:.4f} Hz Timoshenko (EB {eb:.4f}, beta L = {FREE_FREE_BETA_L[mode]})",
            "Timoshenko 1921, transfer matrix", 4))
    return rows


def prestress_rows(r):
    loads = [ratio * EULER_LOAD for ratio in LOAD_RATIOS]
    f2 = [column(r[f"prestress_{k}"], "frequency")[0] ** 2 for k in range(len(LOAD_RATIOS))]
    b = dynamic_cases.slope(loads, f2)
    a = sum(f2) / len(f2) - b * sum(loads) / len(loads)
    misfit = max(abs(y - (a + b * p)) / a for p, y in zip(loads, f2))
    zero = -a / b
    same_mesh = lowest_positive(r[f"column_pinned-pinned_{PRESTRESS_ELEMENTS}"])[0]
    mesh = 1.2 * EULER_LOAD / PRESTRESS_ELEMENTS ** 2 / 6
    ok = (misfit < LINEARITY and abs(-zero - same_mesh) < 1e-4 * same_mesh
          and abs(-zero / EULER_LOAD - 1) < mesh and abs(b / a * EULER_LOAD - 1) < mesh)
    return [[f"pinned-pinned beam, axial load P = {LOAD_RATIOS[0]:g} .. {LOAD_RATIOS[-1]:g} "
             f"P_E (`about: static`), {PRESTRESS_ELEMENTS} elements",
             f"f^2 = {a:.6f} + {b:.6f} P (misfit {misfit:.1e} of f_0^2); zero at P = "
             f"{zero / EULER_LOAD:.6f} P_E; buckling of the same mesh {same_mesh / EULER_LOAD:.6f} "
             "P_E",
             "f^2 = f_0^2 (1 + P / P_E), zero at P = -P_E, P_E = pi^2 EI / L^2",
             "Timoshenko, Young & Weaver ch. 5 (A)",
             f"misfit < {LINEARITY:g}; zero vs same-mesh buckling < 1e-4; zero and slope vs P_E "
             f"< {mesh:.1e} (mesh)" + ok_text(ok)]]


def buckling_rows(r):
    rows = []
    for ends, (ref, formula) in COLUMN_REFERENCE.items():
        p = [lowest_positive(r[f"column_{ends}_{n}"])[0] for n in COLUMN_MESHES]
        order = order_of(*p)
        limit = richardson(p[1], p[2])
        ok = in_band(order) and abs(limit / ref - 1) < EULER_TOLERANCE and p[2] > ref
        rows.append([
            f"Euler load, {ends}, unit column (EA = GA = 1e6), 10/20/40 elements",
            f"{p[2]:.5f} ({p[2] / ref - 1:.1e}); order {order:.2f}; Richardson {limit:.5f}",
            f"{ref:.5f} = {formula}", "Timoshenko & Gere ch. 2 (A)",
            f"limit {limit / ref - 1:.1e} (tolerance {EULER_TOLERANCE:g})" + ok_text(ok)])
    lin = lowest_positive(r[f"column_clamped-free_{NONLINEAR_ELEMENTS}"])[0]
    nonlinear = lowest_positive(r["column_nonlinear"])[0]
    ok = abs(nonlinear / lin - 1) < 1e-4
    rows.append([f"same, clamped-free, `method: nonlinear`, {NONLINEAR_ELEMENTS} elements",
                 f"{nonlinear:.6f} ({nonlinear / lin - 1:.1e} from linear)",
                 f"{EULER_LOAD / 4:.6f}", "Timoshenko & Gere ch. 2 (A)",
                 f"vs linear < 1e-4; vs pi^2 / 4: {nonlinear / (EULER_LOAD / 4) - 1:.2e} (mesh)"
                 + ok_text(ok)])
    return rows


def deep_section(ctx, file="ltb_deep_cantilever.yaml", b=0.01):
    """(EI_z, EI_y, GJ, L) of the deep rectangle b x h: E h b^3 / 12, E b h^3 / 12 and G J with
    Saint-Venant's torsion constant of the rectangle as a series (Timoshenko & Goodier, Theory
    of elasticity, torsion of a rectangular bar),
    J = h b^3 / 3 (1 - 192 b / (pi^5 h) sum tanh((2k+1) pi h / (2 b)) / (2k+1)^5).
    The test takes the same numbers from the program's reader."""
    h, length = 0.2, 2.0
    text = ctx.read_repo_file(MODELS + file)
    if f"rectangle: {{width: {b!r}, height: 0.2}}" not in text:
        raise common.CaseFailure(f"{file}: its section has changed")
    g = E / (2 * (1 + NU))
    series = sum(math.tanh((2 * k + 1) * math.pi * h / (2 * b)) / (2 * k + 1) ** 5
                 for k in range(50))
    j = h * b ** 3 / 3 * (1 - 192 / math.pi ** 5 * b / h * series)
    return E * h * b ** 3 / 12, E * b * h ** 3 / 12, g * j, length


def ltb_rows(ctx, r):
    ei_z, ei_y, gj, length = deep_section(ctx)
    classical = LTB_GAMMA * math.sqrt(ei_z * gj) / length ** 2
    factor = 1 / math.sqrt((1 - ei_z / ei_y) * (1 - gj / ei_y))
    p, lateral = [], True
    for n in LTB_MESHES:
        value, mode = lowest_positive(r[f"ltb_{n}"])
        tip = shape(r[f"ltb_{n}"], mode, "tip")
        lateral = lateral and abs(abs(tip["uy"]) - 1) < 1e-12 and abs(tip["uz"]) < 1e-9
        p.append(value)
    order = order_of(*p)
    limit = richardson(p[1], p[2])
    nonlinear = lowest_positive(r["ltb_nonlinear"])[0]
    ok = lateral and in_band(order) and abs(limit / classical - 1) < LTB_TOLERANCE
    ok_nl = nonlinear > p[1] and abs(nonlinear / p[1] - factor) < 0.5 * (factor - 1)
    shallow, mode = lowest_positive(r["ltb_shallow"])
    tip = shape(r["ltb_shallow"], mode, "tip")
    s_ei_z, s_ei_y, s_gj, _ = deep_section(ctx, "ltb_shallow_cantilever.yaml", 0.04)
    s_classical = LTB_GAMMA * math.sqrt(s_ei_z * s_gj) / length ** 2
    s_factor = 1 / math.sqrt((1 - s_ei_z / s_ei_y) * (1 - s_gj / s_ei_y))
    shallow_nl = lowest_positive(r["ltb_shallow_nonlinear"])[0]
    ok_shallow = (abs(abs(tip["uy"]) - 1) < 1e-12 and abs(tip["uz"]) < 1e-9
                  and abs(shallow / s_classical - 1) < SHALLOW_TOLERANCE)
    return [
        ["lateral-torsional buckling, deep cantilever (h / b = 20, L = 2 m, "
         "models_modal/ltb_deep_cantilever.yaml), tip load at the centroid, `method: linear`, "
         "10/20/40 elements",
         f"{p[2]:.1f} N, lateral mode (tip u_y); order {order:.2f}; Richardson {limit:.1f} N",
         f"{classical:.1f} N = 4.0126 sqrt(EI_z GJ) / L^2 (GJ {gj:.1f} N m^2: Saint-Venant's "
         "series)",
         "Prandtl 1899, Michell 1899; Timoshenko & Gere ch. 6 (A)",
         f"limit {limit / classical - 1:+.2e} (tolerance {LTB_TOLERANCE:g})" + ok_text(ok)],
        ["same, `method: nonlinear`, 20 elements",
         f"{nonlinear:.1f} N = {nonlinear / p[1]:.5f} x linear (same mesh)",
         f"x {factor:.5f} = 1 / sqrt((1 - EI_z / EI_y)(1 - GJ / EI_y)) (uniform bending)",
         "Kirby & Nethercot 1979; Trahair 1993 (prebuckling deflection)",
         "above linear, within half the predicted rise" + ok_text(ok_nl)],
        ["cantilever h / b = 5 (models_modal/ltb_shallow_cantilever.yaml), `method: linear`, 20 "
         "elements",
         f"lowest factor {shallow:.1f} N, lateral (tip u_y 1, u_z "
         + ("< 1e-9" if abs(tip["uz"]) < 1e-9 else f"{tip['uz']:.3g}") + ")",
         f"{s_classical:.1f} N = 4.0126 sqrt(EI_z GJ) / L^2; no in-plane buckling load",
         "Prandtl 1899, Michell 1899 (A)",
         f"{shallow / s_classical - 1:+.2e} (20-element mesh error, tolerance "
         f"{SHALLOW_TOLERANCE:.1e}); the lowest mode lateral (note 1)" + ok_text(ok_shallow)],
        ["same, `method: nonlinear`, 20 elements",
         f"{shallow_nl:.1f} N = {shallow_nl / shallow:.4f} x linear",
         f"x {s_factor:.4f} (uniform bending)",
         "Kirby & Nethercot 1979; Trahair 1993 (prebuckling deflection)",
         "reported, not asserted"],
    ]


def rotating_rows(r):
    runs = []
    for n in ROTATING_MESHES:
        res = r[f"rotating_{n}"]
        omega = {(x["rate"], int(x["mode"])): x["omega"] for x in res.table("modes")}
        per_rate = {}
        for s in res.table("mode_shapes"):
            if s["node"] != "tip":
                continue
            flap = abs(s["uz"]) > abs(s["uy"])
            slot = per_rate.setdefault(s["rate"], {})
            key = "flap" if flap else "chord"
            w = omega[(s["rate"], int(s["mode"]))]
            if key not in slot or w < slot[key]:
                slot[key] = w
        runs.append(per_rate)
    rows, worst = [], 0.0
    all_ok = True
    for lam in range(13):
        ref = chebyshev_flapwise(lam)
        ref_c = math.sqrt(ref ** 2 - lam ** 2)
        f = [run[float(lam)]["flap"] for run in runs]
        c = [run[float(lam)]["chord"] for run in runs]
        order = order_of(*f)
        limit, limit_c = richardson(f[1], f[2]), richardson(c[1], c[2])
        soft = (c[2] ** 2 - (f[2] ** 2 - lam ** 2)) / f[2] ** 2
        ok = (in_band(order) and abs(limit / ref - 1) < ROTATING_TOLERANCE
              and abs(limit_c / ref_c - 1) < ROTATING_TOLERANCE and abs(soft) < SOFTENING_TOLERANCE
              and abs(ref - WRIGHT[lam]) < 5e-5 + 1e-8)
        all_ok = all_ok and ok
        worst = max(worst, abs(ref - WRIGHT[lam]))
        rows.append([f"{lam}", f"{WRIGHT[lam]:.4f}", f"{ref:.5f}", f"{f[2]:.5f}",
                     f"{limit:.5f} ({limit / ref - 1:+.1e})", f"{order:.2f}", f"{ref_c:.5f}",
                     f"{limit_c:.5f} ({limit_c / ref_c - 1:+.1e})", f"{soft:.1e}" + ok_text(ok)])
    return rows, worst, all_ok, runs


def spectrum_row(r):
    f_modal = column(r["pulse_cantilever_modal"], "frequency")[0]
    hist = [x for x in r["pulse_cantilever_dynamic"].history("tip") if x["time"] >= PULSE_END]
    t = numpy.array([x["time"] for x in hist])
    y = numpy.array([x["uz"] for x in hist])
    n = len(t) - 1
    w = 0.5 - 0.5 * numpy.cos(2 * numpy.pi * numpy.arange(n + 1) / n)

    def spectrum(f):
        return abs(numpy.sum(w * y * numpy.exp(-2j * numpy.pi * f * t)))

    df = 1 / (t[-1] - t[0])
    nyquist = 0.5 / (t[1] - t[0])
    k_best = max(range(1, int(nyquist / df)), key=lambda k: spectrum(k * df))
    a, b = (k_best - 1) * df, (k_best + 1) * df
    g = (math.sqrt(5) - 1) / 2
    for _ in range(80):
        c, d = b - g * (b - a), a + g * (b - a)
        if spectrum(c) > spectrum(d):
            b = d
        else:
            a = c
    peak = (a + b) / 2
    ok = abs(peak - f_modal) < PEAK_IN_BINS * df
    return [["steel cantilever (16 elements) struck at the tip, 0.7 s of free vibration "
             "(models_modal/pulse_cantilever_dynamic.yaml, esdirk, step 2e-4)",
             f"spectral peak of the tip u_z {peak:.5f} Hz (Hann window, zoom DFT)",
             f"{f_modal:.5f} Hz: modal analysis of the same structure "
             "(models_modal/pulse_cantilever_modal.yaml)", "modes.csv",
             f"{peak - f_modal:+.1e} Hz = {(peak - f_modal) / df:+.1e} of the resolution "
             f"{df:.3f} Hz (tolerance {PEAK_IN_BINS:g})" + ok_text(ok)]]


def rotating_figure(ctx, runs):
    plt = common.pyplot()
    fig, ax = plt.subplots(figsize=(8.0, 4.5))
    lams = list(range(13))
    ax.plot(lams, WRIGHT, "o", color="black", label="Wright et al. 1982, flapwise (table)")
    ax.plot(lams, [math.sqrt(w ** 2 - l ** 2) for l, w in zip(lams, WRIGHT)], "s",
            color="gray", label="chordwise, sqrt(omega_f^2 - lambda^2)")
    fine = runs[-1]
    n = ROTATING_MESHES[-1]
    ax.plot(lams, [fine[float(l)]["flap"] for l in lams], "-", label=f"flexdyn flapwise, {n} el.")
    ax.plot(lams, [fine[float(l)]["chord"] for l in lams], "--",
            label=f"flexdyn chordwise, {n} el.")
    ax.plot(lams, lams, ":", color="gray", linewidth=0.8, label="omega = lambda")
    ax.set_xlabel("lambda = Omega sqrt(rhoA L^4 / EI)")
    ax.set_ylabel("omega sqrt(rhoA L^4 / EI)")
    ax.set_title("rotating uniform cantilever, first flapwise and chordwise modes")
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    path, link = ctx.figure(PREFIX + "rotating_cantilever")
    common.save_figure(fig, path)
    return link


FREQUENCY = "modal_beam_frequency_test.cpp"
BUCKLING = "modal_buckling_test.cpp"
ROTATING = "modal_rotating_beam_test.cpp"
SPECTRUM = "modal_dynamic_spectrum_test.cpp"
TESTS = [
    ("references: Huang's equation and the transfer matrix",
     [(FREQUENCY, "ModalBeamFrequency.TimoshenkoReferencesAgree")]),
    ("slender cantilever, order 2 to Timoshenko",
     [(FREQUENCY, "ModalBeamFrequency.SlenderCantileverConvergesAtOrderTwoToTimoshenko")]),
    ("stocky cantilever against Timoshenko",
     [(FREQUENCY, "ModalBeamFrequency.StockyCantileverMatchesTimoshenkoNotEulerBernoulli")]),
    ("free-free beam: six rigid-body modes, then bending",
     [(FREQUENCY, "ModalBeamFrequency.FreeFreeBeamHasSixRigidModesThenTimoshenkoBending")]),
    ("pre-stressed pinned-pinned beam",
     [(BUCKLING, "ModalBuckling.PrestressedPinnedBeamFrequencySquaredIsLinearInTheAxialLoad")]),
    ("Euler loads of four end conditions; method nonlinear",
     [(BUCKLING, "ModalBuckling.EulerLoadsOfTheFourEndConditions"),
      (BUCKLING, "ModalBuckling.NonlinearMethodGivesTheEulerLoadOfTheClampedFreeColumn")]),
    ("lateral-torsional buckling",
     [(BUCKLING, "ModalBuckling.DeepCantileverBucklesLaterallyAtPrandtlMichellLoad")]),
    ("rotating cantilever: Wright's table checked, flapwise and chordwise",
     [(ROTATING, "ModalRotatingBeam.WrightTableAgreesWithAnIndependentSolution"),
      (ROTATING, "ModalRotatingBeam.FlapwiseMatchesWrightAndChordwiseIsCentrifugallySoftened")]),
    ("modal frequency against the spectrum of a dynamic run",
     [(SPECTRUM, "ModalDynamicSpectrum.TipSpectrumPeaksAtTheFirstModalFrequency")]),
    ("no spurious in-plane buckling root; no rigid-body mode from a light rotary inertia",
     [(BUCKLING, "ModalBuckling.LinearBucklingFindsNoInPlaneRootUnderATransverseLoad"),
      (FREQUENCY,
       "ModalBeamFrequency.LightRotaryInertiaLeavesTheClampedBeamWithoutRigidModes")]),
]


def sections(ctx):
    """The markdown of the linearized analyses (headings from ###)."""
    ran = ctx.run_all({PREFIX + k: v for k, v in models(ctx).items()})
    r = {k[len(PREFIX):]: v for k, v in ran.items()}
    rows = (beam_rows(r) + prestress_rows(r) + buckling_rows(r) + ltb_rows(ctx, r)
            + spectrum_row(r))
    rot_rows, worst, rot_ok, runs = rotating_rows(r)
    link = rotating_figure(ctx, runs)
    light = column(r["light_rotary_inertia_cantilever"], "omega")
    text = [
        "### Results beside the references",
        wrap(
            "`type: modal` and `type: buckling` runs of the models of "
            "tests/verification/modal_*_test.cpp (models_modal/ and the models the tests write), "
            "read from modes.csv and mode_shapes.csv. The Timoshenko references are computed "
            "here, as in the tests, from Huang's (1961) clamped-free frequency equation and from "
            "the exact transfer matrix of Timoshenko's equations (free-free); the sections use "
            "`formulation: {rotary_inertia: section}` (the lumped rotary inertia is the "
            "section's, Timoshenko's rhoI). Orders are observed over the meshes named; "
            "\"Richardson\" is the order-2 extrapolation of the two finest."),
        common.table(["case", "flexdyn", "reference", "source (grade)", "error / check"], rows),
        "### Rotating cantilever: Wright et al. (1982)",
        wrap(
            "models_modal/rotating_cantilever.yaml: L = EI = rhoA = 1, EA L^2 / EI = 1e7 "
            "(inextensible), clamped at the spin centre, spin about z perpendicular to the beam, "
            "rates lambda = 0..12, 40/80/160 elements. Wright's first flapwise frequencies as "
            "commonly quoted (4 decimals) are checked against an independent Chebyshev "
            f"collocation ({COLLOCATION} intervals) of (EI w'')'' - (T w')' = rhoA omega^2 w, "
            "T = rhoA Omega^2 (L^2 - x^2) / 2: they agree to "
            f"{worst:.1e} (the table's rounding is 5e-5). Chordwise: omega_c^2 = omega_f^2 - "
            "Omega^2 of the inextensible beam; the last column is flexdyn's c^2 - (f^2 - "
            "Omega^2) over f^2 on 160 elements (the section's rotary inertia, 1e-5 rhoA L^2, "
            "takes part in the spin)."),
        common.table(["lambda", "Wright", "collocation", "flexdyn flap (160)",
                      "Richardson (vs collocation)", "order", "chordwise reference",
                      "flexdyn chord, Richardson", "softening check"], rot_rows),
        f"![rotating cantilever: flapwise and chordwise frequencies]({link})",
        "### Notes",
        wrap(
            "1. Linear buckling (`method: linear`) solves (K0 + lambda K1) phi = 0 with K1 the "
            "geometric stiffness of the linear solution's resultants (docs/modal.md): the "
            "classical theory, without the deflection before buckling, so the deep cantilever's "
            "factor converges to Prandtl and Michell's load. `method: nonlinear` follows the "
            "static path and includes that deflection: it raises the load, by about the factor "
            "known for uniform bending. With the first-order initial-displacement terms in K1 "
            "(as before commit 66f04d1) K0 + lambda K1 had an in-plane root on the h / b = 5 "
            "cantilever (1.42e5 N, tip shape u_z, r_y) below the lateral load; the case above "
            "checks that the lowest factor is the lateral one.", "   "),
        wrap(
            "2. Rigid-body modes: models_modal/light_rotary_inertia_cantilever.yaml (rhoI = 1e-7 "
            "rhoA L^2, clamped, 40 elements) gives omega = "
            + ", ".join(f"{w:.4f}" for w in light) + ": its first bending pair is not taken for "
            "rigid-body modes, though it lies below 1e-12 of the largest K_ii / M_ii, set by the "
            "stiff, light rotation dofs (the frequency 0 it got before commit d87701d).", "   "),
        "The linearized analyses' tests (tests/verification):",
        common.table(["case", "test"], [[case, dynamic_cases.test_cell(ctx, tests)]
                                        for case, tests in TESTS]),
    ]
    if not rot_ok:
        text.insert(5, "**The rotating cantilever FAILS a check (marked in the table).**")
    return "\n\n".join(text) + "\n"
