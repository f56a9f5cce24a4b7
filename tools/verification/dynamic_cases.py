"""Dynamic half of tools/verification_report: the cases of docs/dynamics.md's Verification table,
run through the command line (`flexdyn run MODEL --out DIR --quiet`) and evaluated from the
result files (nodes.csv, energy.csv, summary.json), plus the figures of the paper's Example 2
(Fig. 5), the right-angle cantilever and the torque-free body.

`sections(ctx)` returns markdown whose headings start at `###` (the driver writes `## Dynamics`).

The models are those of the tests: tests/verification/models_dynamic/*.yaml and
examples/hub_appendages.yaml as they are (only their `output` line changed where needed), and
the models that tests/verification/dynamics_*_test.cpp write as text, written here with the same
numbers (Python's repr gives the same doubles as the tests' 17-digit `num`). The quantities are
computed with the tests' definitions; references and grades are those of
../shared/reference/REFERENCE.md (relative to the repository root).
"""

import math
import re
import types

import common

PREFIX = "dynamics_"  # run and figure names, apart from the static half's in the same directories


# ------------------------------------------------------------------------------------------------
# Model text

def num(x):
    """A number for YAML text: the shortest text that reads back to the same double."""
    return repr(float(x)) if isinstance(x, float) else str(x)


def vec_text(v):
    return "[" + ", ".join(num(float(x)) for x in v) + "]"


def with_output(text, output_line):
    """TEXT with its `output:` entry (flow or block style, the last top-level key of the
    repository's models) replaced by OUTPUT_LINE."""
    match = re.search(r"^output:.*(\n[ \t]+.*)*\n?", text, flags=re.MULTILINE)
    if match is None:
        return text.rstrip("\n") + "\n" + output_line + "\n"
    return text[:match.start()] + output_line + "\n" + text[match.end():]


def output_every(text):
    """The `every:` of the model's `output:` entry."""
    match = re.search(r"^output:.*(\n[ \t]+.*)*", text, flags=re.MULTILINE)
    if match is None:
        raise common.CaseFailure("no 'output:' in a model text")
    return yaml_number(match.group(0), "every")


def yaml_number(text, key):
    """The first number written as `KEY: number` in TEXT."""
    match = re.search(r"\b" + re.escape(key) + r":\s*([-+0-9.eE]+)", text)
    if match is None:
        raise common.CaseFailure(f"no '{key}:' in a model text")
    return float(match.group(1))


def flow_nodes(text):
    """{id: (position, mass)} of the flow-style node lines `- {id: X, position: [..], ...}`."""
    nodes = {}
    for m in re.finditer(r"-\s*\{id:\s*([^,}]+),\s*position:\s*\[([^\]]*)\]([^}]*)\}", text):
        mass = re.search(r"mass:\s*([-+0-9.eE]+)", m.group(3))
        nodes[m.group(1).strip()] = (tuple(float(x) for x in m.group(2).split(",")),
                                     float(mass.group(1)) if mass else 0.0)
    return nodes


def flow_beams(text):
    """[(id, node_i, node_j)] of the flow-style beam lines `- {id: b, nodes: [i, j], ...}`."""
    return [(m.group(1).strip(), m.group(2).strip(), m.group(3).strip())
            for m in re.finditer(r"-\s*\{id:\s*([^,}]+),\s*nodes:\s*\[([^,\]]+),([^\]]+)\]", text)]


# ------------------------------------------------------------------------------------------------
# Arithmetic on result rows (the tests' helpers of dynamics_helpers.hpp)

def slope(x, y):
    """Least-squares slope of y against x."""
    n = len(x)
    sx, sy = sum(x), sum(y)
    sxx = sum(a * a for a in x)
    sxy = sum(a * b for a, b in zip(x, y))
    return (n * sxy - sx * sy) / (n * sxx - sx * sx)


def zero_crossings(t, y):
    """Times where a sampled signal changes sign: the root of the cubic through the four samples
    around each sign change, found by bisection (dynamics_helpers.hpp zero_crossings)."""
    out = []
    for k in range(1, len(y) - 2):
        if ((y[k] < 0.0) == (y[k + 1] < 0.0)) or y[k] == 0.0:
            continue
        ts, ys = t[k - 1:k + 3], y[k - 1:k + 3]

        def cubic(s):
            total = 0.0
            for i in range(4):
                weight = 1.0
                for j in range(4):
                    if j != i:
                        weight *= (s - ts[j]) / (ts[i] - ts[j])
                total += weight * ys[i]
            return total

        a, b = t[k], t[k + 1]
        rising = y[k] < 0.0
        for _ in range(100):
            mid = 0.5 * (a + b)
            if (cubic(mid) < 0.0) == rising:
                a = mid
            else:
                b = mid
        out.append(0.5 * (a + b))
    return out


def first_peak(t, y, sign, window, threshold):
    """(time, value) of the first sample beyond THRESHOLD in direction SIGN (+1 maximum, -1
    minimum) that is the extreme of all samples within +-WINDOW, refined by the parabola through
    it and its neighbours (dynamics_helpers.hpp first_peak); (nan, nan) if there is none."""
    for k in range(1, len(y) - 1):
        if not sign * y[k] > threshold:
            continue
        if any(abs(t[j] - t[k]) <= window and sign * y[j] > sign * y[k] for j in range(len(y))):
            continue
        a, b, c = sign * y[k - 1], sign * y[k], sign * y[k + 1]
        denom = a - 2 * b + c
        s = 0.5 * (a - c) / denom if denom != 0.0 else 0.0
        return t[k] + s * (t[k + 1] - t[k]), sign * (b - 0.25 * (a - c) * s)
    return math.nan, math.nan


def rk4_step(rate, s, h):
    """One step H of the classical Runge-Kutta method (RK4) for s' = RATE(s), s a tuple
    (dynamics_helpers.hpp rk4_step)."""
    k1 = rate(s)
    k2 = rate(tuple(a + 0.5 * h * b for a, b in zip(s, k1)))
    k3 = rate(tuple(a + 0.5 * h * b for a, b in zip(s, k2)))
    k4 = rate(tuple(a + h * b for a, b in zip(s, k3)))
    return tuple(a + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
                 for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4))


def quaternion(row):
    """Normalised Euler parameters (q0, q1, q2, q3) of a nodes.csv row."""
    q = (row["q0"], row["q1"], row["q2"], row["q3"])
    n = common.norm(q)
    return tuple(x / n for x in q)


def quaternion_distance(a, b):
    """Rotation angle between two orientations given as unit quaternions, |log(A^T B)|, from
    the relative quaternion conj(a) b (accurate near 0; the sign of q is free)."""
    w = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    v = (a[0] * b[1] - b[0] * a[1] - (a[2] * b[3] - a[3] * b[2]),
         a[0] * b[2] - b[0] * a[2] - (a[3] * b[1] - a[1] * b[3]),
         a[0] * b[3] - b[0] * a[3] - (a[1] * b[2] - a[2] * b[1]))
    return 2.0 * math.atan2(common.norm(v), abs(w))


def quaternion_about(axis, angle):
    s = math.sin(angle / 2)
    return (math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s)


def omega(row):
    return (row["wx"], row["wy"], row["wz"])


def velocity(row):
    return (row["vx"], row["vy"], row["vz"])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def scale(s, v):
    return tuple(s * x for x in v)


def largest_drift(values, reference, normaliser):
    """max |value - reference| / normaliser over VALUES."""
    return max(abs(v - reference) for v in values) / normaliser


def ratio(a, b):
    return a / b if b != 0.0 else math.inf


# ------------------------------------------------------------------------------------------------
# 1. Torque-free rigid body near its intermediate axis (REFERENCE.md 4, grade A):
#    dynamics_rigid_body_test.cpp

BODY_INERTIA = (1.0, 2.0, 3.0)
BODY_OMEGA0 = (0.1, 1.0, 0.1)  # intermediate axis b2 with 10 % about b1 and b3
BODY_T_END = 100.0
BODY_EVERY = 0.05
BODY_RTOL = 1e-10              # invariants (atol = 1e-4 rtol) and Rodrigues vs Euler
BODY_ATOL = 1e-14              # Rodrigues vs Euler
BODY_RK4_RTOL = 1e-12          # comparison with RK4 (atol 1e-15; 1e-16 at rtol / 10)
BODY_THREE_FLIPS = 33.0        # t <= 33 holds the first three flips
BODY_AGREEMENT = 1e-6          # Rodrigues vs Euler over three flips (MODEL_FORMAT.md: same answer)


def body_yaml(parameters, rtol, atol, t_end=BODY_T_END):
    return ("title: torque-free asymmetric rigid body\n"
            f"analysis: {{type: dynamic, t_end: {num(t_end)}, rtol: {num(rtol)}, "
            f"atol: {num(atol)}}}\n"
            f"rotations: {{parameters: {parameters}}}\n"
            "nodes:\n"
            f"  - {{id: body, position: [0, 0, 0], mass: 1, inertia: {vec_text(BODY_INERTIA)}, "
            f"angular_velocity: {vec_text(BODY_OMEGA0)}}}\n"
            f"output: {{every: {num(BODY_EVERY)}, vtk: false}}\n")


def body_models():
    """The runs of the three rigid-body tests: invariants at rtol and rtol/10 (atol = 1e-4
    rtol); Rodrigues vs Euler with atol BODY_ATOL (the Rodrigues run at rtol/10 is the same as
    the invariants' one); RK4 comparison at rtol 1e-12 and 1e-13."""
    r = BODY_RTOL
    return {
        "body_rod": body_yaml("rodrigues", r, 1e-4 * r),
        "body_rod_10": body_yaml("rodrigues", r / 10, 1e-4 * (r / 10)),
        "body_rod_cmp": body_yaml("rodrigues", r, BODY_ATOL),
        "body_eul": body_yaml("euler", r, BODY_ATOL),
        "body_eul_10": body_yaml("euler", r / 10, BODY_ATOL / 10),
        "body_rk": body_yaml("rodrigues", BODY_RK4_RTOL, 1e-15),
        "body_rk_10": body_yaml("rodrigues", BODY_RK4_RTOL / 10, 1e-16),
    }


def body_kinetic(w):
    return 0.5 * sum(i * x * x for i, x in zip(BODY_INERTIA, w))


def body_momentum(q, w):
    """Global angular momentum R I omega (REFERENCE.md 4)."""
    m = common.rotation_matrix(dict(q0=q[0], q1=q[1], q2=q[2], q3=q[3]))
    return common.mat_vec(m, tuple(i * x for i, x in zip(BODY_INERTIA, w)))


def body_invariants(result):
    """Largest relative drifts of the kinetic energy (energy.csv) and of R I omega (nodes.csv)
    over the output times, sign changes of omega2 (flips), smallest |q0|, and the run's
    statistics (as `invariants` of dynamics_rigid_body_test.cpp)."""
    rows = result.history("body")
    k0 = body_kinetic(BODY_OMEGA0)
    h0 = tuple(i * x for i, x in zip(BODY_INERTIA, BODY_OMEGA0))  # R = identity at t = 0
    energy = max(abs(e["kinetic"] - k0) for e in result.energy()) / k0
    momentum = max(common.distance(body_momentum(quaternion(r), omega(r)), h0)
                   for r in rows) / common.norm(h0)
    flips = sum(1 for a, b in zip(rows, rows[1:]) if (a["wy"] < 0) != (b["wy"] < 0))
    return dict(energy=energy, momentum=momentum, flips=flips,
                min_q0=min(abs(r["q0"]) for r in rows),
                steps=result.stat("steps"), rebases=result.stat("rebases"))


def body_difference(a, b, t_max=math.inf):
    """Largest |omega_a - omega_b| and rotation angle between two runs over t <= T_MAX."""
    dw = dr = 0.0
    for ra, rb in zip(a.history("body"), b.history("body")):
        if ra["time"] > t_max:
            break
        dw = max(dw, common.distance(omega(ra), omega(rb)))
        dr = max(dr, quaternion_distance(quaternion(ra), quaternion(rb)))
    return dw, dr


def rigid_rate(s):
    """Euler's equations I w' = (I w) x w in body axes and quaternion kinematics q' = q (0, w)/2
    (q maps body to global): the independent integration of dynamics_rigid_body_test.cpp."""
    w1, w2, w3, q0, q1, q2, q3 = s
    i1, i2, i3 = BODY_INERTIA
    h1, h2, h3 = i1 * w1, i2 * w2, i3 * w3
    return ((h2 * w3 - h3 * w2) / i1, (h3 * w1 - h1 * w3) / i2, (h1 * w2 - h2 * w1) / i3,
            0.5 * (-q1 * w1 - q2 * w2 - q3 * w3), 0.5 * (q0 * w1 + q2 * w3 - q3 * w2),
            0.5 * (q0 * w2 + q3 * w1 - q1 * w3), 0.5 * (q0 * w3 + q1 * w2 - q2 * w1))


def rk4_reference(t_end, every, substeps):
    """States (w1, w2, w3, q0, q1, q2, q3) at t = k every, classical RK4 with SUBSTEPS steps per
    output interval, the quaternion normalised at each output (as the test's rk4_reference)."""
    s = BODY_OMEGA0 + (1.0, 0.0, 0.0, 0.0)
    h = every / substeps
    out = [s]
    for _ in range(round(t_end / every)):
        for _ in range(substeps):
            s = rk4_step(rigid_rate, s, h)
        n = common.norm(s[3:])
        s = s[:3] + tuple(x / n for x in s[3:])
        out.append(s)
    return out


def against_rk4(result, fine, coarse):
    """Largest omega and rotation differences of a run from the RK4 states FINE, and RK4's own
    error estimate |coarse - fine| / 15 (order 4, step ratio 2)."""
    rows = result.history("body")
    if len(rows) != len(fine):
        raise common.CaseFailure(f"{result.name}: {len(rows)} outputs, RK4 {len(fine)}")
    dw = max(common.distance(omega(r), f[:3]) for r, f in zip(rows, fine))
    dr = max(quaternion_distance(quaternion(r), f[3:]) for r, f in zip(rows, fine))
    ew = max(common.distance(c[:3], f[:3]) for c, f in zip(coarse, fine)) / 15.0
    er = max(quaternion_distance(c[3:], f[3:]) for c, f in zip(coarse, fine)) / 15.0
    return dw, dr, ew, er


# Dense output at fixed steps (DynamicsRigidBody.DenseOutputKeepsTheOrder): max_step = h with
# tolerances that never bind, output times (every 0.073) inside the steps.
DENSE_STEPS = (0.2, 0.1, 0.05, 0.025)
DENSE_EVERY, DENSE_T_END = 0.073, 2.19
SLOPE_BAND = (4.0, 7.5)  # around the method's order 6 (dynamics_integrator_order_test.cpp)


def dense_yaml(h):
    return ("title: torque-free rigid body, dense output\n"
            f"analysis: {{type: dynamic, t_end: {num(DENSE_T_END)}, rtol: 0.1, atol: 0.1, "
            f"max_step: {num(h)}}}\n"
            "rotations: {parameters: euler}\n"
            "nodes:\n"
            f"  - {{id: body, position: [0, 0, 0], mass: 1, inertia: {vec_text(BODY_INERTIA)}, "
            f"angular_velocity: {vec_text(BODY_OMEGA0)}}}\n"
            f"output: {{every: {num(DENSE_EVERY)}, vtk: false}}\n")


def dense_models():
    return {f"dense_{k}": dense_yaml(h) for k, h in enumerate(DENSE_STEPS)}


def dense_errors(results):
    """[(h, error at the interior outputs, error at the last output)] against RK4 at 73 steps
    per output interval; error = |omega - omega_RK4| + rotation angle (as in the test)."""
    reference = rk4_reference(DENSE_T_END, DENSE_EVERY, 73)
    out = []
    for k, h in enumerate(DENSE_STEPS):
        rows = results[f"dense_{k}"].history("body")
        if len(rows) != len(reference):
            raise common.CaseFailure(f"dense output h = {h}: {len(rows)} outputs")
        inner = max(common.distance(omega(r), f[:3]) + quaternion_distance(quaternion(r), f[3:])
                    for r, f in zip(rows[1:-1], reference[1:-1]))
        end = common.distance(omega(rows[-1]), reference[-1][:3])
        out.append((h, inner, end))
    return out


# ------------------------------------------------------------------------------------------------
# 2. First bending frequency of a steel cantilever (REFERENCE.md 3, grade A):
#    dynamics_cantilever_frequency_test.cpp

STEEL = dict(E=2.1e11, nu=0.3, rho=7850.0, radius=0.01, length=1.0, shear_factor=0.9)
BETA_L = 1.875104              # REFERENCE.md 3: first root of cos x cosh x + 1 = 0
CANTILEVER_MESHES = (4, 8, 16)
CANTILEVER_V0 = 0.005          # tip amplitude v0 phi(L) / omega_1 = 1.1e-4 L: linear response
CANTILEVER_PERIODS = 1.15      # crossings at 0, T/2, T
CANTILEVER_SAMPLES = 200       # outputs per period
ORDER_BAND = (1.7, 2.3)        # two-node elements, lumped mass: frequency error O(l0^2)


def steel_rod():
    """EA, GA, GJ, EI, rhoA, rhoJ of the circular steel rod (the test's steel_rod)."""
    s = STEEL
    g = s["E"] / (2.0 * (1.0 + s["nu"]))
    a = math.pi * s["radius"] * s["radius"]
    i = math.pi * s["radius"] ** 4 / 4.0
    return dict(ea=s["E"] * a, ga=s["shear_factor"] * g * a, gj=g * 2.0 * i, ei=s["E"] * i,
                rho_a=s["rho"] * a, rho_j=s["rho"] * 2.0 * i)


def euler_bernoulli_omega1():
    """omega_1 = (beta_1 L)^2 sqrt(EI / (rhoA L^4)) (REFERENCE.md 3)."""
    s = steel_rod()
    return BETA_L * BETA_L * math.sqrt(s["ei"] / (s["rho_a"] * STEEL["length"] ** 4))


def mode_sigma():
    bl = BETA_L
    return (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))


def mode1(x):
    """First cantilever mode phi(x) = cosh bx - cos bx - sigma (sinh bx - sin bx) and phi'."""
    b = BETA_L / STEEL["length"]
    sigma = mode_sigma()
    bx = b * x
    return (math.cosh(bx) - math.cos(bx) - sigma * (math.sinh(bx) - math.sin(bx)),
            b * (math.sinh(bx) + math.sin(bx) - sigma * (math.cosh(bx) - math.cos(bx))))


def shear_correction():
    """First-order shear correction of omega_1 from Rayleigh's quotient with the shear
    compliance: d omega / omega = -(1/2) (EI / kGA) int phi'''^2 / int phi''^2 (midpoint rule,
    4000 points)."""
    s = steel_rod()
    b = BETA_L / STEEL["length"]
    sigma = mode_sigma()
    points = 4000
    i2 = i3 = 0.0
    for k in range(points):
        bx = b * STEEL["length"] * (k + 0.5) / points
        d2 = b * b * (math.cosh(bx) + math.cos(bx) - sigma * (math.sinh(bx) + math.sin(bx)))
        d3 = b * b * b * (math.sinh(bx) - math.sin(bx) - sigma * (math.cosh(bx) + math.cos(bx)))
        i2 += d2 * d2
        i3 += d3 * d3
    return -0.5 * s["ei"] / s["ga"] * i3 / i2


def cantilever_yaml(elements):
    """The beam along x clamped at x = 0, started straight with the velocity of the first mode
    in the x-z plane: v_z = v0 phi(x), w_y = -v0 phi'(x)."""
    s = steel_rod()
    period = 2.0 * math.pi / euler_bernoulli_omega1()
    lines = [f"title: steel cantilever, first bending mode, {elements} elements",
             f"analysis: {{type: dynamic, t_end: {num(CANTILEVER_PERIODS * period)}, "
             "rtol: 1.0e-6, atol: 1.0e-10}",
             "sections:",
             f"  - {{id: rod, EA: {num(s['ea'])}, GA2: {num(s['ga'])}, GA3: {num(s['ga'])}, "
             f"GJ: {num(s['gj'])}, EI2: {num(s['ei'])}, EI3: {num(s['ei'])}, "
             f"rhoA: {num(s['rho_a'])}, rhoJ: {num(s['rho_j'])}, rhoI2: 0, rhoI3: 0}}",
             "nodes:"]
    for k in range(elements + 1):
        x = STEEL["length"] * k / elements
        phi, dphi = mode1(x)
        lines.append(f"  - {{id: n{k}, position: {vec_text((x, 0.0, 0.0))}, "
                     f"velocity: {vec_text((0.0, 0.0, CANTILEVER_V0 * phi))}, "
                     f"angular_velocity: {vec_text((0.0, -CANTILEVER_V0 * dphi, 0.0))}}}")
    lines.append("beams:")
    for k in range(elements):
        lines.append(f"  - {{id: b{k}, nodes: [n{k}, n{k + 1}], section: rod, e2: [0, 1, 0]}}")
    lines += ["supports:", "  - {node: n0, fix: all}",
              f"output: {{every: {num(period / CANTILEVER_SAMPLES)}, nodes: [n{elements}], "
              "elements: none, vtk: false}"]
    return "\n".join(lines) + "\n"


def cantilever_models():
    return {f"cantilever_{n}": cantilever_yaml(n) for n in CANTILEVER_MESHES}


def measured_omega1(result, elements):
    """omega_1 from the zero crossings of the tip u_z (t = 0 is one: the beam starts straight
    with its largest velocity); the half period is the least-squares slope of the crossing
    times against their index."""
    rows = result.history(f"n{elements}")
    crossings = [0.0] + zero_crossings([r["time"] for r in rows], [r["uz"] for r in rows])
    if len(crossings) != 3:
        raise common.CaseFailure(f"{result.name}: {len(crossings)} zero crossings, expected 3")
    return math.pi / slope(list(range(len(crossings))), crossings)


def cantilever_study(results):
    """Frequencies per mesh, observed order, Richardson limits (order 2 and observed) and the
    references, as in FirstBendingFrequencyConvergesToEulerBernoulli."""
    w = {n: measured_omega1(results[f"cantilever_{n}"], n) for n in CANTILEVER_MESHES}
    w4, w8, w16 = (w[n] for n in CANTILEVER_MESHES)
    order = math.log2((w8 - w4) / (w16 - w8))

    def extrapolate(p):
        return w16 + (w16 - w8) / (2.0 ** p - 1.0)

    limit = extrapolate(2.0)
    omega_eb = euler_bernoulli_omega1()
    shear = shear_correction()
    return dict(omega=w, order=order, limit=limit,
                uncertainty=abs(extrapolate(order) - limit),
                richardson_error=abs(w16 - w8) / (2.0 ** order - 1.0),
                omega_eb=omega_eb, shear=shear, omega_t=omega_eb * (1.0 + shear),
                steps={n: results[f"cantilever_{n}"].stat("steps") for n in CANTILEVER_MESHES})


# ------------------------------------------------------------------------------------------------
# 3. Free flight (REFERENCE.md 5, grade A): models_dynamic/free_flight.yaml,
#    dynamics_free_flight_test.cpp

FREE_FLIGHT_FILE = "tests/verification/models_dynamic/free_flight.yaml"
FREE_PULSE_END = 0.1
FREE_IMPULSE_TOLERANCE = 1e-6


def free_flight_models(ctx):
    return {"free_flight": ctx.read_repo_file(FREE_FLIGHT_FILE)}


def straight_member_lumps(text):
    """{node id: (lumped mass, lumped rotary inertia about the element axis, about the two
    section axes)} of the straight member of free_flight.yaml: half rhoA l0 per element and
    node, and diag(rhoJ l0, rhoI l0 + rhoA l0^3 / 12, same) / 2 (MODEL_FORMAT.md, paper eqs 62,
    63). Interior nodes are '<member>/<k>'. Also the member's unit axis."""
    member = re.search(r"-\s*\{id:\s*([^,}]+),\s*section:\s*[^,}]+,\s*from:\s*([^,}]+),"
                       r"\s*to:\s*([^,}]+),\s*elements:\s*(\d+)", text)
    name, member_from, member_to = (member.group(k).strip() for k in (1, 2, 3))
    elements = int(member.group(4))
    rho_a, rho_j = yaml_number(text, "rhoA"), yaml_number(text, "rhoJ")
    rho_i2, rho_i3 = yaml_number(text, "rhoI2"), yaml_number(text, "rhoI3")
    if rho_i2 != rho_i3:
        raise common.CaseFailure("free flight: the lumped inertia below needs rhoI2 = rhoI3")
    nodes = flow_nodes(text)
    length = common.distance(nodes[member_from][0], nodes[member_to][0])
    l0 = length / elements
    half = (0.5 * rho_a * l0, 0.5 * rho_j * l0, 0.5 * (rho_i2 * l0 + rho_a * l0 ** 3 / 12.0))
    ids = [member_from] + [f"{name}/{k}" for k in range(1, elements)] + [member_to]
    lumps = {i: (0.0, 0.0, 0.0) for i in ids}
    for a, b in zip(ids, ids[1:]):
        lumps[a] = add(lumps[a], half)
        lumps[b] = add(lumps[b], half)
    axis = scale(1.0 / length, common.sub(nodes[member_to][0], nodes[member_from][0]))
    return lumps, axis


def free_flight_checks(result, text):
    """Momentum vs impulse, K + U and angular momentum about the origin after the pulse,
    energy.csv total over the whole run (MomentumImpulseAndEnergyThroughTheProgram)."""
    force = tuple(float(x) for x in
                  re.search(r"force:\s*\[([^\]]*)\]", text).group(1).split(","))
    lumps, axis = straight_member_lumps(text)
    if axis != (1.0, 0.0, 0.0):
        raise common.CaseFailure("free flight: the member is expected along x")
    impulse = scale(FREE_PULSE_END, force)
    by_time = {}
    for r in result.nodes():
        by_time.setdefault(r["time"], []).append(r)
    energy = result.energy()
    p_error = e_drift = h_drift = 0.0
    e_after = h_after = None
    for e in energy:
        rows = by_time[e["time"]]
        p = h = (0.0, 0.0, 0.0)
        for r in rows:
            m, j1, j2 = lumps[r["node"]]
            x = (r["x"], r["y"], r["z"])
            p = add(p, scale(m, velocity(r)))
            # the node's lumped inertia is diag(j1, j2, j2) in its initial axes = the global
            # axes (the conserving model holds it fixed in the node axes): R J omega
            jw = (j1 * r["wx"], j2 * r["wy"], j2 * r["wz"])
            rot = common.rotation_matrix(dict(zip(("q0", "q1", "q2", "q3"), quaternion(r))))
            h = add(h, add(cross(x, scale(m, velocity(r))), common.mat_vec(rot, jw)))
        if e["time"] < FREE_PULSE_END + 1e-12:
            continue
        p_error = max(p_error, common.distance(p, impulse) / common.norm(impulse))
        if e_after is None:
            e_after, h_after = e["kinetic"] + e["strain"], h
        e_drift = max(e_drift, abs(e["kinetic"] + e["strain"] - e_after) / e_after)
        h_drift = max(h_drift, common.distance(h, h_after) / common.norm(h_after))
    peak = max(e["kinetic"] + e["strain"] for e in energy)
    total_drift = largest_drift([e["total"] for e in energy], energy[0]["total"], peak)
    steps = result.stat("steps")
    rtol = yaml_number(text, "rtol")
    return dict(impulse=impulse, p_error=p_error, e_drift=e_drift, h_drift=h_drift,
                total_drift=total_drift, steps=steps, rtol=rtol, bound=steps * rtol)


# ------------------------------------------------------------------------------------------------
# 4. Observed order of the integrator: dynamics_integrator_order_test.cpp

SWEEP_RTOLS = (1e-5, 1e-6, 1e-7, 1e-8)
REFERENCE_RTOL, REFERENCE_ATOL = 1e-13, 1e-16
FIXED_BEAM_STEPS = (0.04, 0.02, 0.01, 0.005)
FIXED_BODY_STEPS = (0.4, 0.2, 0.1, 0.05)
LOOSE_TOLERANCE = 1e-1


def small_beam_yaml(t_end, rtol, atol, max_step):
    """A soft cantilever of 2 elements vibrating after an initial tip velocity and spin."""
    return ("title: soft cantilever, order study\n"
            f"analysis: {{type: dynamic, t_end: {num(t_end)}, rtol: {num(rtol)}, "
            f"atol: {num(atol)}, max_step: {num(max_step)}}}\n"
            "sections:\n"
            "  - {id: s, EA: 10, GA2: 10, GA3: 10, GJ: 1, EI2: 1, EI3: 1, rhoA: 1, rhoJ: 0.02, "
            "rhoI2: 0.01, rhoI3: 0.01}\n"
            "nodes:\n"
            "  - {id: root, position: [0, 0, 0]}\n"
            "  - {id: tip, position: [1, 0, 0], velocity: [0, 0.3, 0.5], "
            "angular_velocity: [0.2, 0, 0]}\n"
            "members:\n"
            "  - {id: m, section: s, from: root, to: tip, elements: 2}\n"
            "supports:\n  - {node: root, fix: all}\n"
            f"output: {{every: {num(t_end)}, nodes: [tip], elements: none, vtk: false}}\n")


def order_body_yaml(t_end, rtol, atol, max_step):
    """The rigid body of REFERENCE.md 4 with Euler parameters (no re-basing restarts)."""
    return ("title: torque-free rigid body, order study\n"
            f"analysis: {{type: dynamic, t_end: {num(t_end)}, rtol: {num(rtol)}, "
            f"atol: {num(atol)}, max_step: {num(max_step)}}}\n"
            "rotations: {parameters: euler}\n"
            "nodes:\n"
            "  - {id: body, position: [0, 0, 0], mass: 1, inertia: [1, 2, 3], "
            "angular_velocity: [0.1, 1.0, 0.1]}\n"
            f"output: {{every: {num(t_end)}, vtk: false}}\n")


def order_models():
    models = {"sweep_ref": small_beam_yaml(5.0, REFERENCE_RTOL, REFERENCE_ATOL, 1e3)}
    for k, rtol in enumerate(SWEEP_RTOLS):
        models[f"sweep_{k}"] = small_beam_yaml(5.0, rtol, 1e-3 * rtol, 1e3)
    models["fixed_beam_ref"] = small_beam_yaml(2.0, REFERENCE_RTOL, REFERENCE_ATOL, 2.0)
    for k, h in enumerate(FIXED_BEAM_STEPS):
        models[f"fixed_beam_{k}"] = small_beam_yaml(2.0, LOOSE_TOLERANCE, LOOSE_TOLERANCE, h)
    models["fixed_body_ref"] = order_body_yaml(2.0, REFERENCE_RTOL, REFERENCE_ATOL, 2.0)
    for k, h in enumerate(FIXED_BODY_STEPS):
        models[f"fixed_body_{k}"] = order_body_yaml(2.0, LOOSE_TOLERANCE, LOOSE_TOLERANCE, h)
    return models


def final_error(run, ref, node):
    """|position| + |velocity| + |omega| differences + rotation angle of the final state."""
    a, b = run.history(node)[-1], ref.history(node)[-1]
    return (common.distance((a["x"], a["y"], a["z"]), (b["x"], b["y"], b["z"]))
            + common.distance(velocity(a), velocity(b)) + common.distance(omega(a), omega(b))
            + quaternion_distance(quaternion(a), quaternion(b)))


def tolerance_sweep(results):
    """[(rtol, rhs evaluations, error)] and the order: minus the slope of log error against
    log N (ToleranceSweepOnSmallBeam)."""
    ref = results["sweep_ref"]
    points = [(rtol, results[f"sweep_{k}"].stat("rhs_evaluations"),
               final_error(results[f"sweep_{k}"], ref, "tip"))
              for k, rtol in enumerate(SWEEP_RTOLS)]
    order = -slope([math.log(n) for _, n, _ in points], [math.log(e) for _, _, e in points])
    return points, order


def fixed_step_study(results, stem, node, steps, t_end=2.0):
    """[(h, steps taken, rejected, error)] and the slope of log error against log h; every
    step but the first few of length h (ARKODE's first step grows to h)."""
    ref = results[f"{stem}_ref"]
    points = []
    for k, h in enumerate(steps):
        run = results[f"{stem}_{k}"]
        taken, rejected = run.stat("steps"), run.stat("rejected_steps")
        if taken > round(t_end / h) + 10 or rejected != 0:
            raise common.CaseFailure(f"{run.name}: {taken} steps, {rejected} rejected: "
                                     "not a fixed-step run")
        points.append((h, taken, rejected, final_error(run, ref, node)))
    order = slope([math.log(h) for h, *_ in points], [math.log(p[3]) for p in points])
    return points, order


# ------------------------------------------------------------------------------------------------
# 5. Spin-up on a prescribed hub (Kane et al. 1987): models_dynamic/spin_up.yaml,
#    dynamics_spin_up_test.cpp

SPIN_UP_FILE = "tests/verification/models_dynamic/spin_up.yaml"
SPIN_SPEED, SPIN_TIME = 6.0, 15.0  # w_s and T of the angle function in spin_up.yaml


def spin_up_models(ctx):
    return {"spin_up": ctx.read_repo_file(SPIN_UP_FILE)}


def hub_angle(t):
    """The prescribed hub angle of spin_up.yaml (Kane et al. 1987 spin-up profile)."""
    if t < SPIN_TIME:
        return SPIN_SPEED / SPIN_TIME * (t * t / 2 + (SPIN_TIME / (2 * math.pi)) ** 2
                                         * (math.cos(2 * math.pi * t / SPIN_TIME) - 1))
    return SPIN_SPEED * (t - SPIN_TIME / 2)


def spin_up_checks(result, text):
    """Hub orientation vs the profile, tip deflection across the beam in the frame turning with
    the hub, its largest values in the first and last second after the spin-up, the
    quasi-static bound 11 q L^4 / (120 EI) under the peak load q = rhoA (2 w_s / T) L, and the
    energy.csv total drift relative to the final kinetic energy."""
    length = common.distance(flow_nodes(text)["hub"][0], flow_nodes(text)["tip"][0])
    rho_a, ei = yaml_number(text, "rhoA"), yaml_number(text, "EI2")
    hub, tip = result.history("hub"), result.history("tip")
    t_end = tip[-1]["time"]
    hub_error = max(quaternion_distance(quaternion(h),
                                        quaternion_about((0.0, 0.0, 1.0), hub_angle(h["time"])))
                    for h in hub)
    deflection = [(r["time"], -math.sin(hub_angle(r["time"])) * r["x"]
                   + math.cos(hub_angle(r["time"])) * r["y"]) for r in tip]
    t_max, d_max = max(deflection, key=lambda p: abs(p[1]))
    first_after = max(abs(d) for t, d in deflection if SPIN_TIME < t <= SPIN_TIME + 1.0)
    last = max(abs(d) for t, d in deflection if t > t_end - 1.0)
    q_tip = rho_a * (2.0 * SPIN_SPEED / SPIN_TIME) * length  # peak load at the tip
    energy = result.energy()
    return dict(omega1=BETA_L ** 2 * math.sqrt(ei / (rho_a * length ** 4)),  # REFERENCE.md 3
                elements=int(yaml_number(text, "elements")), hub_error=hub_error,
                max_deflection=abs(d_max), t_max=t_max, first_after=first_after, last=last,
                bound=11.0 * q_tip * length ** 4 / (120.0 * ei),
                total_drift=largest_drift([e["total"] for e in energy], energy[0]["total"],
                                          energy[-1]["kinetic"]),
                kinetic=energy[-1]["kinetic"], steps=result.stat("steps"),
                rtol=yaml_number(text, "rtol"), deflection=deflection)


# ------------------------------------------------------------------------------------------------
# 6. Right-angle cantilever (Simo & Vu-Quoc 1988; REFERENCE.md 6, grade C):
#    models_dynamic/right_angle_cantilever.yaml, dynamics_right_angle_test.cpp

RIGHT_ANGLE_FILE = "tests/verification/models_dynamic/right_angle_cantilever.yaml"
# (what, node, sign, published value, published time): REFERENCE.md 6
RIGHT_ANGLE_PEAKS = (
    ("tip first maximum", "tip", +1, 8.29, 7.7),
    ("tip first minimum", "tip", -1, -9.67, 16.0),
    ("elbow first maximum", "elbow", +1, 5.50, 3.05),
    ("elbow first minimum", "elbow", -1, -3.87, 10.8),
)
AMPLITUDE_TOLERANCE, TIME_TOLERANCE = 0.5, 1.0   # digitising uncertainty, REFERENCE.md 6
PEAK_WINDOW, PEAK_THRESHOLD = 1.5, 1.0          # as the test's first_peak search


def right_angle_models(ctx):
    return {"right_angle": ctx.read_repo_file(RIGHT_ANGLE_FILE)}


def right_angle_peaks(result):
    """[(what, node, value, time, published value, published time)] of the first peaks of u_z."""
    out = []
    for what, node, sign, value, time in RIGHT_ANGLE_PEAKS:
        rows = result.history(node)
        t_peak, v_peak = first_peak([r["time"] for r in rows], [r["uz"] for r in rows], sign,
                                    PEAK_WINDOW, PEAK_THRESHOLD)
        out.append((what, node, v_peak, t_peak, value, time))
    return out


# ------------------------------------------------------------------------------------------------
# 7. Flexible pendulum under gravity: dynamics_gravity_energy_test.cpp

GRAVITY = (0.0, 0.0, -9.81)
PENDULUM_RTOL = 1e-8
ROUND_OFF = 1e-11  # W vs sum m g . u, a linear invariant: round-off of ~1e4 terms


def pendulum_yaml(rtol):
    return ("title: flexible pendulum released from rest\n"
            f"analysis: {{type: dynamic, t_end: 3.0, rtol: {num(rtol)}, "
            f"atol: {num(1e-3 * rtol)}}}\n"
            f"gravity: {vec_text(GRAVITY)}\n"
            "sections:\n"
            "  - {id: s, EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GJ: 10, EI2: 10, EI3: 10, rhoA: 1.0, "
            "rhoJ: 0.02, rhoI2: 0.01, rhoI3: 0.01}\n"
            "nodes:\n"
            "  - {id: pin, position: [0, 0, 0]}\n"
            "  - {id: end, position: [1, 0, 0], mass: 0.2, inertia: [0.001, 0.001, 0.001]}\n"
            "members:\n"
            "  - {id: rod, section: s, from: pin, to: end, elements: 4}\n"
            "supports:\n"
            "  - {node: pin, fix: translations}\n"
            "output: {every: 0.01, elements: none, vtk: false}\n")


PENDULUM_MASSES = {"pin": 0.125, "rod/1": 0.25, "rod/2": 0.25, "rod/3": 0.25, "end": 0.325}
# lumped masses: half rhoA l0 = 0.125 per element and node (l0 = 0.25), plus 0.2 at `end`


def pendulum_models():
    return {"pendulum": pendulum_yaml(PENDULUM_RTOL),
            "pendulum_10": pendulum_yaml(PENDULUM_RTOL / 10)}


def pendulum_balance(result):
    """Largest |total - total(0)| and |W - sum m g . u| relative to the largest kinetic energy
    (PendulumKeepsKineticPlusStrainMinusWork)."""
    energy = result.energy()
    k_max = max(e["kinetic"] for e in energy)
    work = {}
    for r in result.nodes():
        work[r["time"]] = work.get(r["time"], 0.0) + PENDULUM_MASSES[r["node"]] * sum(
            g * u for g, u in zip(GRAVITY, (r["ux"], r["uy"], r["uz"])))
    return dict(total_drift=largest_drift([e["total"] for e in energy], energy[0]["total"],
                                          k_max),
                work_error=max(abs(e["external_work"] - work[e["time"]]) for e in energy) / k_max,
                kinetic_max=k_max, strain_max=max(e["strain"] for e in energy),
                steps=result.stat("steps"))


# ------------------------------------------------------------------------------------------------
# 8. Conserving vs paper inertia: dynamics_inertia_model_test.cpp

SPIN = 2.0            # rad/s about z
SPIN_ELEMENTS = 4
INERTIA_RTOL = 1e-8


def spinning_yaml(inertia, stiffness, bend, t_end, rtol):
    """A free beam from (-1, 0, 0) to (1, 0, 0) spinning about z with an out-of-plane bending
    velocity v_z = bend (1 - 3 x^2) / 2."""
    lines = [f"title: free spinning beam, inertia {inertia}",
             f"analysis: {{type: dynamic, t_end: {num(t_end)}, rtol: {num(rtol)}, "
             f"atol: {num(1e-3 * rtol)}}}",
             f"formulation: {{inertia: {inertia}}}",
             "sections:",
             f"  - {{id: s, EA: {num(1e3 * stiffness)}, GA2: {num(1e3 * stiffness)}, "
             f"GA3: {num(1e3 * stiffness)}, GJ: {num(stiffness)}, EI2: {num(stiffness)}, "
             f"EI3: {num(stiffness)}, rhoA: 1.0, rhoJ: 0.01, rhoI2: 0.005, rhoI3: 0.005}}",
             "nodes:"]
    for k in range(SPIN_ELEMENTS + 1):
        x = -1.0 + 2.0 * k / SPIN_ELEMENTS
        v = (0.0, SPIN * x, bend * (1.0 - 3.0 * x * x) / 2.0)   # W z x (x, 0, 0) + bending
        lines.append(f"  - {{id: n{k}, position: {vec_text((x, 0.0, 0.0))}, "
                     f"velocity: {vec_text(v)}, "
                     f"angular_velocity: {vec_text((0.0, 0.0, SPIN))}}}")
    lines.append("beams:")
    for k in range(SPIN_ELEMENTS):
        lines.append(f"  - {{id: b{k}, nodes: [n{k}, n{k + 1}], section: s}}")
    lines.append("output: {every: 0.01, elements: none, vtk: false}")
    return "\n".join(lines) + "\n"


def inertia_models():
    models = {}
    for inertia in ("conserving", "paper"):
        models[f"spinning_{inertia}"] = spinning_yaml(inertia, 1.0, 0.5, 5.0, INERTIA_RTOL)
        models[f"spinning_{inertia}_10"] = spinning_yaml(inertia, 1.0, 0.5, 5.0,
                                                         INERTIA_RTOL / 10)
        # stiff beam (first free-free bending frequency 56 rad/s, 28 times the spin), small
        # bending velocity: almost rigid spin
        models[f"rigid_spin_{inertia}"] = spinning_yaml(inertia, 100.0, 0.01, 2.0, INERTIA_RTOL)
    return models


def mechanical_energy_drift(result):
    """max |K + U - (K + U)(0)| / (K + U)(0) (energy.csv)."""
    energy = result.energy()
    e0 = energy[0]["kinetic"] + energy[0]["strain"]
    return largest_drift([e["kinetic"] + e["strain"] for e in energy], e0, e0)


def models_apart(a, b, length=2.0):
    """Largest node distance / LENGTH and rotation angle between two runs."""
    dx = dr = 0.0
    for ra, rb in zip(a.nodes(), b.nodes()):
        if (ra["time"], ra["node"]) != (rb["time"], rb["node"]):
            raise common.CaseFailure(f"{a.name} and {b.name}: rows differ")
        dx = max(dx, common.distance((ra["x"], ra["y"], ra["z"]), (rb["x"], rb["y"], rb["z"])))
        dr = max(dr, quaternion_distance(quaternion(ra), quaternion(rb)))
    return dx / length, dr


# ------------------------------------------------------------------------------------------------
# 9. Failure paths: dynamics_failure_test.cpp

NON_FINITE_FILE = "tests/verification/models_dynamic/fails_non_finite.yaml"
MASSLESS_FILE = "tests/verification/models_dynamic/fails_massless_node.yaml"
EXPECTED_EXIT = {"fails_non_finite": 1, "fails_massless_node": 2}


def failure_models(ctx):
    return {"fails_non_finite": ctx.read_repo_file(NON_FINITE_FILE),
            "fails_massless_node": ctx.read_repo_file(MASSLESS_FILE)}


def failure_message(result):
    """The stderr line with the scratch directory cut from the model path."""
    line = result.stderr.strip()
    return re.sub(r"^.*/" + re.escape(PREFIX), "", line)


# ------------------------------------------------------------------------------------------------
# 10. The paper's Example 2: rigid hub with flexible appendages (examples/hub_appendages.yaml)

HUB_FILE = "examples/hub_appendages.yaml"
HUB_SNAPSHOTS = 6  # shapes at t = 0, t_end / 5, ..., t_end


def hub_models(ctx):
    text = ctx.read_repo_file(HUB_FILE)
    every = output_every(text)
    return {"hub": with_output(text, f"output: {{every: {num(every)}, elements: none, "
                                     "vtk: false}")}


def hub_geometry(text):
    """Node positions and lumped masses (node mass plus half rho A l0 of each beam), the beam
    chain in member order, and the hub node (the one with a rotary inertia)."""
    nodes = flow_nodes(text)
    beams = flow_beams(text)
    rho_a = yaml_number(text, "rho") * math.pi * yaml_number(text, "radius") ** 2
    mass = {i: m for i, (x, m) in nodes.items()}
    for _, a, b in beams:
        half = 0.5 * rho_a * common.distance(nodes[a][0], nodes[b][0])
        mass[a] += half
        mass[b] += half
    chain = [beams[0][1]] + [b for _, a, b in beams]
    if any(a != c for (_, a, _), c in zip(beams, chain)):
        raise common.CaseFailure("hub example: the beams do not form one chain in file order")
    hub = re.search(r"\{id:\s*([^,}]+),[^}]*inertia:", text).group(1).strip()
    return mass, chain, hub


def shape_times(times):
    """HUB_SNAPSHOTS output times, equally spaced from the first to the last (the nearest)."""
    wanted = [times[0] + (times[-1] - times[0]) * k / (HUB_SNAPSHOTS - 1)
              for k in range(HUB_SNAPSHOTS)]
    return [min(times, key=lambda s: abs(s - w)) for w in wanted]


def x_y_angle(v):
    """Direction of V's projection on the x-y plane, radians."""
    return math.atan2(v[1], v[0])


def angle_step(a, b):
    """B - A wrapped to [-pi, pi): the turn from direction A to direction B."""
    return (b - a + math.pi) % (2 * math.pi) - math.pi


def hub_checks(result, text):
    """Final kinetic energy, energy total relative to it, hub and centre-of-mass distances from
    the origin, antisymmetry of the two tips, turns of the hub and of the appendages, the
    largest lag of the tip behind the hub, statistics."""
    mass, chain, hub = hub_geometry(text)
    by_time = {}
    for r in result.nodes():
        by_time.setdefault(r["time"], {})[r["node"]] = r
    total_mass = sum(mass.values())
    hub_distance = com_distance = antisymmetry = 0.0
    turned, previous = 0.0, None
    hub_turned, hub_previous = 0.0, None
    lag = (0.0, 0.0)  # (largest lag of the tip behind the hub's b1 axis in x-y, its time)
    first, last = chain[0], chain[-1]
    for t in sorted(by_time):
        rows = by_time[t]
        hub_distance = max(hub_distance, common.norm((rows[hub]["x"], rows[hub]["y"],
                                                      rows[hub]["z"])))
        com = scale(1.0 / total_mass, tuple(
            sum(mass[n] * rows[n][c] for n in rows) for c in ("x", "y", "z")))
        com_distance = max(com_distance, common.norm(com))
        antisymmetry = max(antisymmetry, common.norm(
            tuple(rows[first][c] + rows[last][c] for c in ("x", "y", "z"))))
        angle = x_y_angle((rows[last]["x"], rows[last]["y"]))  # tip direction in x-y
        b1 = [row[0] for row in common.rotation_matrix(rows[hub])]  # the hub's b1 axis
        hub_angle = x_y_angle(b1)
        if previous is not None:
            turned += angle_step(previous, angle)
            hub_turned += angle_step(hub_previous, hub_angle)
        previous, hub_previous = angle, hub_angle
        lag = max(lag, (angle_step(angle, hub_angle), t))
    energy = result.energy()
    kinetic = energy[-1]["kinetic"]
    return dict(kinetic=kinetic, strain=energy[-1]["strain"],
                total_error=largest_drift([e["total"] for e in energy], energy[0]["total"],
                                          kinetic),
                hub=hub, hub_distance=hub_distance, com_distance=com_distance,
                antisymmetry=antisymmetry, tips=(first, last), turned=turned,
                hub_turned=hub_turned, lag=lag[0], lag_time=lag[1],
                t_end=energy[-1]["time"], chain=chain, by_time=by_time, energy=energy,
                shape_times=shape_times(sorted(by_time)),
                tilt=max(abs(rows[last]["z"]) for rows in by_time.values()),
                arm=common.distance(flow_nodes(text)[hub][0], flow_nodes(text)[last][0]),
                steps=result.stat("steps"), rejected=result.stat("rejected_steps"),
                rhs=result.stat("rhs_evaluations"), rebases=result.stat("rebases"))


# ------------------------------------------------------------------------------------------------
# Figures

def hub_shapes_figure(ctx, hub):
    """x-y projections of the nodes in member order at the shape times, overlaid."""
    plt = common.pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 6.0))
    colors = plt.cm.viridis([k / (len(hub["shape_times"]) - 1)
                             for k in range(len(hub["shape_times"]))])
    for color, t in zip(colors, hub["shape_times"]):
        rows = hub["by_time"][t]
        xs = [rows[n]["x"] for n in hub["chain"]]
        ys = [rows[n]["y"] for n in hub["chain"]]
        ax.plot(xs, ys, "-o", color=color, markersize=3, linewidth=1.2, label=f"t = {t:.4g} s")
        ax.plot([rows[hub["hub"]]["x"]], [rows[hub["hub"]]["y"]], "s", color=color,
                markersize=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x [in]")
    ax.set_ylabel("y [in]")
    ax.set_title("hub with appendages (paper Example 2, Fig. 5): x-y projections")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    path, link = ctx.figure(PREFIX + "hub_shapes")
    common.save_figure(fig, path)
    return link


def hub_energy_figure(ctx, hub):
    """Kinetic, strain, external work and total; the change of the total on its own scale."""
    plt = common.pyplot()
    energy = hub["energy"]
    t = [e["time"] for e in energy]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    for key, label, style in (("kinetic", "kinetic", "-"), ("strain", "strain", "-"),
                              ("external_work", "external work", "--"), ("total", "total", "-")):
        top.plot(t, [e[key] for e in energy], style, label=label)
    top.set_ylabel("energy [lbf in]")
    top.legend(fontsize=8)
    top.grid(True, linewidth=0.3)
    top.set_title("hub with appendages: energy balance")
    bottom.plot(t, [e["total"] - energy[0]["total"] for e in energy], color="C3")
    bottom.set_ylabel("total - total(0) [lbf in]")
    bottom.set_xlabel("t [s]")
    bottom.grid(True, linewidth=0.3)
    fig.tight_layout()
    path, link = ctx.figure(PREFIX + "hub_energy")
    common.save_figure(fig, path)
    return link


def right_angle_figure(ctx, result, peaks):
    """u_z of tip and elbow over the run with the published first peaks (REFERENCE.md 6) and
    their digitising uncertainty as error bars."""
    plt = common.pyplot()
    fig, ax = plt.subplots(figsize=(8.0, 4.5))
    for node, color in (("tip", "C0"), ("elbow", "C1")):
        rows = result.history(node)
        ax.plot([r["time"] for r in rows], [r["uz"] for r in rows], color=color,
                label=f"{node}, flexdyn")
        published = [(t, v) for _, n, _, _, v, t in peaks if n == node]
        ax.errorbar([t for t, _ in published], [v for _, v in published],
                    xerr=TIME_TOLERANCE, yerr=AMPLITUDE_TOLERANCE, fmt="s", color=color,
                    markerfacecolor="white", capsize=3,
                    label=f"{node}, Simo & Vu-Quoc 1988 (REFERENCE.md 6)")
    ax.set_xlim(0.0, 30.0)
    ax.set_xlabel("t")
    ax.set_ylabel("u_z")
    ax.set_title("right-angle cantilever, elbow pulse (models_dynamic/right_angle_cantilever.yaml)")
    ax.axhline(0.0, color="black", linewidth=0.5)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    path, link = ctx.figure(PREFIX + "right_angle")
    common.save_figure(fig, path)
    return link


def body_figure(ctx, result):
    """Angular velocity components (body axes) of the torque-free body: the flips of w2."""
    plt = common.pyplot()
    rows = result.history("body")
    t = [r["time"] for r in rows]
    fig, ax = plt.subplots(figsize=(8.0, 3.8))
    for key, label in (("wx", "w1"), ("wy", "w2 (intermediate axis)"), ("wz", "w3")):
        ax.plot(t, [r[key] for r in rows], label=label, linewidth=1.0)
    ax.set_ylim(-1.15, 1.45)
    ax.set_xlabel("t")
    ax.set_ylabel("angular velocity, body axes")
    ax.set_title("torque-free body, inertia (1, 2, 3), spin near the intermediate axis")
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8, loc="upper center", ncol=3)
    fig.tight_layout()
    path, link = ctx.figure(PREFIX + "rigid_body")
    common.save_figure(fig, path)
    return link


# ------------------------------------------------------------------------------------------------
# Report

def run_everything(ctx):
    """All models in one batch (the longest first, so that the two processes stay busy)."""
    models = {}
    models.update(spin_up_models(ctx))
    models.update(hub_models(ctx))
    models.update(right_angle_models(ctx))
    models.update(cantilever_models())
    models.update(free_flight_models(ctx))
    models.update(body_models())
    models.update(inertia_models())
    models.update(pendulum_models())
    models.update(order_models())
    models.update(dense_models())
    models.update(failure_models(ctx))
    ran = ctx.run_all({PREFIX + name: text for name, text in models.items()}, expect_ok=False)
    results = {name[len(PREFIX):]: r for name, r in ran.items()}
    for name, r in results.items():
        expected = EXPECTED_EXIT.get(name, 0)
        if r.returncode != expected:
            raise common.CaseFailure(f"{name}: flexdyn exited with {r.returncode}, expected "
                                     f"{expected}: {r.stderr.strip()}")
    return results, models


def sections(ctx):
    """The markdown of the dynamic cases (headings from ###)."""
    results, models = run_everything(ctx)
    m = measurements(results, models)
    parts = [results_section(ctx, m, results), hub_section(ctx, m, models),
             right_angle_section(ctx, m, results), notes_section(m, results),
             tests_section(ctx)]
    return "\n\n".join(parts) + "\n"


def measurements(results, models):
    """Every number of the report, computed once from the runs."""
    m = types.SimpleNamespace()
    # torque-free body (dynamics_rigid_body_test.cpp)
    m.inv = body_invariants(results["body_rod"])
    m.inv10 = body_invariants(results["body_rod_10"])
    m.body_bound = m.inv["steps"] * BODY_RTOL
    rk4_fine = rk4_reference(BODY_T_END, BODY_EVERY, 50)     # h = 1e-3
    rk4_coarse = rk4_reference(BODY_T_END, BODY_EVERY, 25)   # h = 2e-3, for RK4's own error
    m.rk4_flips = sum(1 for a, b in zip(rk4_fine, rk4_fine[1:]) if (a[1] < 0) != (b[1] < 0))
    m.dw3, m.dr3 = body_difference(results["body_rod_cmp"], results["body_eul"],
                                   BODY_THREE_FLIPS)
    m.dw, m.dr = body_difference(results["body_rod_cmp"], results["body_eul"])
    m.ew_rod, m.er_rod = body_difference(results["body_rod_cmp"], results["body_rod_10"])
    m.ew_eul, m.er_eul = body_difference(results["body_eul"], results["body_eul_10"])
    m.rk_dw, m.rk_dr, m.rk_ew, m.rk_er = against_rk4(results["body_rk"], rk4_fine, rk4_coarse)
    m.own_w, m.own_r = body_difference(results["body_rk"], results["body_rk_10"])
    m.dense = dense_errors(results)
    m.dense_order = slope([math.log(h) for h, _, _ in m.dense],
                          [math.log(e) for _, e, _ in m.dense])
    # cantilever, free flight, integrator order
    m.cant = cantilever_study(results)
    m.free = free_flight_checks(results["free_flight"], models["free_flight"])
    m.sweep, m.sweep_order = tolerance_sweep(results)
    m.fixed_beam, m.fixed_beam_order = fixed_step_study(results, "fixed_beam", "tip",
                                                        FIXED_BEAM_STEPS)
    m.fixed_body, m.fixed_body_order = fixed_step_study(results, "fixed_body", "body",
                                                        FIXED_BODY_STEPS)
    # spin-up, right-angle cantilever, pendulum, inertia models, failures, hub
    m.spin = spin_up_checks(results["spin_up"], models["spin_up"])
    m.right_angle_elements = int(yaml_number(models["right_angle"], "elements"))
    m.right_angle_every = output_every(models["right_angle"])
    m.peaks = right_angle_peaks(results["right_angle"])
    m.pend = pendulum_balance(results["pendulum"])
    m.pend10 = pendulum_balance(results["pendulum_10"])
    m.drift = {k: mechanical_energy_drift(results[f"spinning_{k}"])
               for k in ("conserving", "conserving_10", "paper", "paper_10")}
    m.paper_bound = results["spinning_paper"].stat("steps") * INERTIA_RTOL
    m.conserving_bound = results["spinning_conserving"].stat("steps") * INERTIA_RTOL
    m.rigid_dx, m.rigid_dr = models_apart(results["rigid_spin_conserving"],
                                          results["rigid_spin_paper"])
    m.non_finite = results["fails_non_finite"]
    m.massless = results["fails_massless_node"]
    m.kept = m.non_finite.times()
    m.hub = hub_checks(results["hub"], models["hub"])
    return m


def verdict(ok):
    """Appended to a check that fails, so that a failing case cannot pass unnoticed."""
    return "" if ok else " **FAILS**"


def in_band(x, band):
    return band[0] < x < band[1]


def results_rows(m):
    """Rows of the table of results beside the references."""
    sci = common.sci
    inv, inv10, cant, free, spin = m.inv, m.inv10, m.cant, m.free, m.spin
    rows = []
    # REFERENCE.md 4: energy 1/2 w . I w and R I w conserved; the tests' bound steps x rtol
    ok = (inv["energy"] < m.body_bound and inv["momentum"] < m.body_bound
          and 3 * inv10["energy"] < inv["energy"] and 3 * inv10["momentum"] < inv["momentum"]
          and inv["flips"] == m.rk4_flips and inv["min_q0"] < 0.05 and inv["rebases"] > 0)
    rows.append([
        f"torque-free body (1, 2, 3) near the intermediate axis, t = 0..{BODY_T_END:g}, "
        f"rtol {BODY_RTOL:g}",
        f"energy drift {sci(inv['energy'])}, angular momentum R I omega drift "
        f"{sci(inv['momentum'])} (at the output times), {inv['flips']} flips, "
        f"{inv['rebases']} re-basings, min abs(q0) {sci(inv['min_q0'])}",
        f"exact conservation; {m.rk4_flips} flips in RK4", "REFERENCE.md 4 (A)",
        f"bound steps x rtol = {inv['steps']} x {BODY_RTOL:g} = {sci(m.body_bound)}; at rtol "
        f"{BODY_RTOL / 10:g}: {sci(inv10['energy'])}, {sci(inv10['momentum'])} "
        f"({ratio(inv['energy'], inv10['energy']):.1f}x, "
        f"{ratio(inv['momentum'], inv10['momentum']):.1f}x smaller; at least 3x asked)"
        + verdict(ok)])
    w_bound, r_bound = 2 * (m.ew_rod + m.ew_eul), 2 * (m.er_rod + m.er_eul)
    ok = (m.dw3 < BODY_AGREEMENT and m.dr3 < BODY_AGREEMENT and m.dw < w_bound
          and m.dr < r_bound)
    rows.append([
        "same, Rodrigues vs Euler parameters (`rotations: {parameters: euler}`)",
        f"first 3 flips (t <= {BODY_THREE_FLIPS:g}): omega {sci(m.dw3)}, rotation "
        f"{sci(m.dr3)} rad apart; whole run: {sci(m.dw)}, {sci(m.dr)} rad",
        "identical motion", "REFERENCE.md 4 (A)",
        f"3 flips: < {BODY_AGREEMENT:g}; whole run: < 2x the sum of the runs' own error "
        f"estimates (against rtol/10) = {sci(w_bound)}, {sci(r_bound)} rad" + verdict(ok)])
    w_bound, r_bound = 2 * (m.own_w + m.rk_ew), 2 * (m.own_r + m.rk_er)
    ok = m.rk_dw < w_bound and m.rk_dr < r_bound
    rows.append([
        f"same vs an independent RK4 (h = 1e-3) of Euler's equations + quaternions, rtol "
        f"{BODY_RK4_RTOL:g}",
        f"omega {sci(m.rk_dw)}, rotation {sci(m.rk_dr)} rad",
        f"RK4 error estimate {sci(m.rk_ew)}, {sci(m.rk_er)} rad (h vs 2h)",
        "independent integration",
        f"< 2x the sum of both error estimates (flexdyn's from rtol/10: {sci(m.own_w)}, "
        f"{sci(m.own_r)}) = {sci(w_bound)}, {sci(r_bound)} rad" + verdict(ok)])
    rows.append([
        f"same, dense output at fixed steps h = {DENSE_STEPS[0]:g} ... {DENSE_STEPS[-1]:g} "
        f"(`max_step`, loose tolerances, outputs every {DENSE_EVERY:g})",
        f"output error {sci(m.dense[0][1])} ... {sci(m.dense[-1][1])}, order "
        f"{m.dense_order:.2f} (step ends {sci(m.dense[0][2])} ... {sci(m.dense[-1][2])})",
        "order 6 of the steps", "RK4 at h = 1e-3; Hermite interpolation",
        f"slope in [{SLOPE_BAND[0]:g}, {SLOPE_BAND[1]:g}]"
        + verdict(in_band(m.dense_order, SLOPE_BAND))])
    w = cant["omega"]
    for n in CANTILEVER_MESHES:
        rows.append([
            f"steel cantilever (L/r = {STEEL['length'] / STEEL['radius']:g}, rhoI = 0), first "
            f"bending frequency, {n} elements",
            f"{w[n]:.4f} rad/s ({cant['steps'][n]} steps)",
            f"{cant['omega_eb']:.4f} rad/s (Euler-Bernoulli)", "REFERENCE.md 3 (A)",
            f"{w[n] / cant['omega_eb'] - 1:+.2e} vs EB"])
    n8, n16 = CANTILEVER_MESHES[1], CANTILEVER_MESHES[2]
    ok = (in_band(cant["order"], ORDER_BAND)
          and abs(w[n16] - cant["omega_t"]) < 1.5 * cant["richardson_error"]
          and abs(cant["limit"] - cant["omega_t"]) < cant["uncertainty"])
    rows.append([
        f"same, observed order ({'/'.join(str(n) for n in CANTILEVER_MESHES)} elements) and "
        f"Richardson limit (order 2, {n8}/{n16})",
        f"order {cant['order']:.3f}; limit {cant['limit']:.4f} rad/s "
        f"({cant['limit'] / cant['omega_eb'] - 1:+.2e} vs EB)",
        f"order 2; shear-corrected {cant['omega_t']:.4f} rad/s (EB x (1 "
        f"{cant['shear']:+.3e}), Rayleigh's quotient)", "REFERENCE.md 3 (A)",
        f"order in [{ORDER_BAND[0]:g}, {ORDER_BAND[1]:g}]; limit "
        f"{cant['limit'] / cant['omega_t'] - 1:+.1e} from the shear-corrected value, within "
        f"its uncertainty (order 2 vs observed) {cant['uncertainty'] / cant['omega_t']:.1e}"
        + verdict(ok)])
    ok = (free["p_error"] < FREE_IMPULSE_TOLERANCE and free["e_drift"] < free["bound"]
          and free["h_drift"] < free["bound"] and free["total_drift"] < free["bound"])
    rows.append([
        f"free-flying beam (models_dynamic/free_flight.yaml), force and moment pulse 0 <= t < "
        f"{FREE_PULSE_END:g}",
        f"momentum vs impulse {sci(free['p_error'])}; K + U drift after the pulse "
        f"{sci(free['e_drift'])}; angular momentum {sci(free['h_drift'])}; energy.csv total "
        f"{sci(free['total_drift'])}",
        f"impulse F x {FREE_PULSE_END:g} = {common.vec(free['impulse'], 2)}; constants",
        "REFERENCE.md 5 (A)",
        f"impulse < {FREE_IMPULSE_TOLERANCE:g}, the others < steps x rtol = {free['steps']} x "
        f"{free['rtol']:g} = {sci(free['bound'])}" + verdict(ok)])
    rows.append([
        f"observed order, tolerance sweep rtol {SWEEP_RTOLS[0]:g}..{SWEEP_RTOLS[-1]:g} against "
        f"rtol {REFERENCE_RTOL:g}, small beam (2 elements, t = 0..5)",
        f"error ~ N^-{m.sweep_order:.2f} (N right-hand sides: "
        + ", ".join(f"{n}: {sci(e)}" for _, n, e in m.sweep) + ")",
        "6", "Verner 6(5)",
        f"slope in [{SLOPE_BAND[0]:g}, {SLOPE_BAND[1]:g}]"
        + verdict(in_band(m.sweep_order, SLOPE_BAND))])
    rows.append([
        f"observed order, fixed steps (`max_step` = h, rtol = atol = {LOOSE_TOLERANCE:g}), "
        f"small beam h = {FIXED_BEAM_STEPS[0]:g}..{FIXED_BEAM_STEPS[-1]:g} / rigid body h = "
        f"{FIXED_BODY_STEPS[0]:g}..{FIXED_BODY_STEPS[-1]:g}, t = 0..2",
        f"{m.fixed_beam_order:.2f} / {m.fixed_body_order:.2f} (errors "
        f"{sci(m.fixed_beam[0][3])} ... {sci(m.fixed_beam[-1][3])} / "
        f"{sci(m.fixed_body[0][3])} ... {sci(m.fixed_body[-1][3])})",
        "6", "Verner 6(5)",
        f"slope in [{SLOPE_BAND[0]:g}, {SLOPE_BAND[1]:g}]; no rejected step, steps <= t/h + 10"
        + verdict(in_band(m.fixed_beam_order, SLOPE_BAND)
                  and in_band(m.fixed_body_order, SLOPE_BAND))])
    ok = (spin["hub_error"] < 1e-12 and spin["max_deflection"] < spin["bound"]
          and spin["last"] < 2.0 * spin["first_after"] and spin["total_drift"] < spin["rtol"])
    rows.append([
        f"spin-up to {SPIN_SPEED:g} rad/s (above omega_1 = {spin['omega1']:.2f} rad/s) in "
        f"{SPIN_TIME:g} s, Kane et al. 1987 beam, {spin['elements']} elements "
        "(models_dynamic/spin_up.yaml)",
        f"hub orientation error {sci(spin['hub_error'])} rad; max tip deflection "
        f"{spin['max_deflection']:.3f} at t = {spin['t_max']:.2f}; after the spin-up "
        f"{spin['first_after']:.4f} (first second), {spin['last']:.4f} (last second); energy "
        f"total {sci(spin['total_drift'])} of the final kinetic energy",
        f"quasi-static non-rotating bound {spin['bound']:.3f}; no growth after the spin-up",
        "analytic bounds (A)",
        f"hub < 1e-12 rad (round-off); deflection < bound; last second < 2x first; energy < "
        f"rtol = {spin['rtol']:g}" + verdict(ok)])
    for what, node, value, time, ref_value, ref_time in m.peaks:
        ok = abs(value - ref_value) < AMPLITUDE_TOLERANCE and abs(time - ref_time) < TIME_TOLERANCE
        rows.append([
            f"right-angle cantilever, elbow pulse, {m.right_angle_elements} elements per leg: "
            f"{what}",
            f"{value:+.3f} at t = {time:.2f}", f"{ref_value:+.2f} at t = {ref_time:.2f}",
            "REFERENCE.md 6 (C), Simo & Vu-Quoc 1988",
            f"{value - ref_value:+.3f}, {time - ref_time:+.2f} s (tolerance "
            f"+-{AMPLITUDE_TOLERANCE:g}, +-{TIME_TOLERANCE:g} s)" + verdict(ok)])
    pend, pend10 = m.pend, m.pend10
    bound = pend["steps"] * PENDULUM_RTOL
    ok = (pend["total_drift"] < bound and 3 * pend10["total_drift"] < pend["total_drift"]
          and pend["work_error"] < ROUND_OFF and pend10["work_error"] < ROUND_OFF
          and pend["strain_max"] > 1e-4 * pend["kinetic_max"])
    rows.append([
        f"flexible pendulum under gravity, released from rest, rtol {PENDULUM_RTOL:g}",
        f"total drift {sci(pend['total_drift'])} of the largest kinetic energy; W vs sum "
        f"m g . u {sci(pend['work_error'])}; largest strain energy "
        f"{pend['strain_max'] / pend['kinetic_max']:.1e} of the largest kinetic",
        "0; linear invariant", "energy balance (A)",
        f"bound steps x rtol = {sci(bound)}; at rtol {PENDULUM_RTOL / 10:g}: "
        f"{sci(pend10['total_drift'])} ({ratio(pend['total_drift'], pend10['total_drift']):.1f}x "
        f"smaller); W < {ROUND_OFF:g}" + verdict(ok)])
    d = m.drift
    ok = (d["conserving"] < m.conserving_bound and 3 * d["conserving_10"] < d["conserving"]
          and d["paper"] > m.paper_bound and abs(d["paper_10"] - d["paper"]) < 0.1 * d["paper"])
    rows.append([
        "conserving vs paper inertia (`formulation: {inertia: ...}`), flexible spinning beam, "
        f"t = 0..5, rtol {INERTIA_RTOL:g}",
        f"energy drift {sci(d['conserving'])} (conserving), {sci(d['paper'], 2)} (paper); at "
        f"rtol {INERTIA_RTOL / 10:g}: {sci(d['conserving_10'])}, {sci(d['paper_10'], 2)}",
        "conserving exact", "eqs 63-69 vs eq 72",
        f"conserving < steps x rtol = {sci(m.conserving_bound)} and falling with rtol "
        f"({ratio(d['conserving'], d['conserving_10']):.1f}x); paper beyond its bound "
        f"{sci(m.paper_bound)} and the same at both rtol "
        f"({abs(d['paper_10'] / d['paper'] - 1):.1e} apart)" + verdict(ok)])
    rows.append([
        "conserving vs paper inertia, almost rigid spin (EI = 100, t = 0..2)",
        f"{sci(m.rigid_dx)} of L, {sci(m.rigid_dr)} rad apart", "same motion", "eqs 63-69",
        "< 1e-3" + verdict(m.rigid_dx < 1e-3 and m.rigid_dr < 1e-3)])
    nf = m.non_finite
    rows.append([
        "load turning NaN at t = 0.5 (models_dynamic/fails_non_finite.yaml)",
        f"exit {nf.returncode}, \"{failure_message(nf)}\", summary \"{nf.stat('status')}\", "
        f"{len(m.kept)} output times kept (t = {m.kept[0]:g}..{m.kept[-1]:g})",
        "exit 1, the rows before the failure kept", "MODEL_FORMAT.md", "exit code, rows"
        + verdict(nf.stat("status") == "failed" and abs(m.kept[-1] - 0.49) < 1e-12)])
    ml = m.massless
    rows.append([
        "free node without mass (models_dynamic/fails_massless_node.yaml)",
        f"exit {ml.returncode}, \"{failure_message(ml)}\", {len(ml.energy())} result rows",
        "exit 2, the node named", "MODEL_FORMAT.md", "exit code, message"
        + verdict("node 'loose'" in ml.stderr and not ml.energy())])
    return rows


def results_section(ctx, m, results):
    table = common.table(["case", "flexdyn", "reference", "source (grade)", "error / check"],
                         results_rows(m))
    figure = body_figure(ctx, results["body_rod"])
    return ("### Results beside the references\n\n"
            "Each case is a `flexdyn run` of the model named or of the model its test writes "
            "(tests/verification/dynamics_*_test.cpp), evaluated from nodes.csv, energy.csv and "
            "summary.json with the tests' definitions. \"Drift\" is the largest deviation over "
            "the output times from the initial value, relative (notes 1 and 2 below).\n\n"
            + table + "\n\n"
            f"![torque-free body: angular velocity components]({figure})\n\n"
            f"The torque-free body at rtol {BODY_RTOL:g} (Rodrigues parameters): w2, the spin "
            f"about the intermediate axis, changes sign {m.inv['flips']} times in "
            f"t = 0..{BODY_T_END:g}.\n\n"
            "Checked by the tests only: the right-angle cantilever with 20 elements per leg "
            "(`FLEXDYN_LONG_TESTS=1`; about four times the cost of the 10-element run, beyond "
            "the report's time budget). Every other dynamic verification test has its case in "
            "the table: the fixed-step studies only need `max_step` and loose tolerances in the "
            "model file.")


def hub_section(ctx, m, models):
    hub = m.hub
    shapes = hub_shapes_figure(ctx, hub)
    energy = hub_energy_figure(ctx, hub)
    sci = common.sci
    rtol = yaml_number(models["hub"], "rtol")
    # Examples.HubWithAppendagesBendsBackAndKeepsItsSymmetryAndEnergy asks 1e-8 of the arm for
    # the positions; the same here
    position_tolerance = 1e-8 * hub["arm"]
    first, last = hub["tips"]
    rows = [
        [f"final kinetic energy (t = {hub['t_end']:g} s)", f"{hub['kinetic']:.6g} lbf in",
         f"strain energy then {hub['strain']:.6g} lbf in"],
        ["energy total = kinetic + strain - work", sci(hub["total_error"]),
         "largest abs(total - total(0)) / final kinetic energy; 0 (exact balance), asked < "
         f"rtol = {rtol:g}" + verdict(hub["total_error"] < rtol)],
        [f"hub (node {hub['hub']}) displacement from the origin", f"{sci(hub['hub_distance'])} in",
         "largest over the output times; 0 by the symmetry of the two appendages, asked < "
         f"1e-8 of the arm = {sci(position_tolerance)} in"
         + verdict(hub["hub_distance"] < position_tolerance)],
        ["centre of mass from the origin", f"{sci(hub['com_distance'])} in",
         "lumped masses; 0 for a free structure under pure moments (REFERENCE.md 5)"
         + verdict(hub["com_distance"] < position_tolerance)],
        [f"tips {first} and {last}: abs(x_{first} + x_{last})", f"{sci(hub['antisymmetry'])} in",
         f"0 by symmetry (arm {hub['arm']:g} in)"
         + verdict(hub["antisymmetry"] < position_tolerance)],
        [f"turn of the hub in x-y by t = {hub['t_end']:g} s",
         f"{math.degrees(hub['hub_turned']):.1f} deg ({hub['hub_turned'] / (2 * math.pi):.2f} "
         "turn)", "direction of the hub's b1 axis in the x-y plane, followed through the "
         "outputs"],
        [f"turn of the appendages in x-y by t = {hub['t_end']:g} s",
         f"{math.degrees(hub['turned']):.1f} deg ({hub['turned'] / (2 * math.pi):.2f} turn)",
         f"direction of tip {last} in the x-y plane, followed through the outputs"],
        [f"largest lag of tip {last} behind the hub's b1 axis in x-y",
         f"{math.degrees(hub['lag']):.1f} deg at t = {hub['lag_time']:g} s",
         "the appendages bend back as the moment spins the hub up (0 for rigid ones)"],
        [f"largest out-of-plane displacement abs(z) of tip {last}",
         f"{hub['tilt']:.3f} in", "the b1 moment tilts the spin axis"],
        ["integrator steps (summary.json)",
         f"{hub['steps']} ({hub['rejected']} rejected), {hub['rhs']} right-hand sides, "
         f"{hub['rebases']} re-basing{'' if hub['rebases'] == 1 else 's'}",
         f"ARKODE Verner 6(5), rtol {rtol:g}"],
    ]
    times = ", ".join(f"{t:g}" for t in hub["shape_times"])
    return ("### The paper's Fig. 5: hub with appendages\n\n"
            "examples/hub_appendages.yaml (the paper's section 7, Example 2; docs/dynamics.md "
            "lists what the paper does not give and the example chooses), run as it is with "
            "`output: {every: ..., elements: none, vtk: false}`. The paper gives no numbers for "
            "its Fig. 5 (\"Projections of displacements on x-y plane\", at several times), and "
            "the example chooses the lengths and the run time the paper does not give and reads "
            "its units (moments of 1000 and 5 kip in, tip masses weighing 0.05 lb), so the "
            "figure below is a qualitative comparison only: what it shows are appendages "
            "bending back and lagging behind a hub spun up by a large moment. "
            "What is checked are the conservation laws and symmetries of the free structure "
            "under pure moments, in the table.\n\n"
            f"![hub with appendages, x-y projections]({shapes})\n\n"
            f"x-y projections at t = {times} s, nodes joined in member order "
            f"({hub['chain'][0]} ... {hub['chain'][-1]}), the hub (node {hub['hub']}) as a "
            "square.\n\n"
            f"![hub with appendages, energy balance]({energy})\n\n"
            + common.table(["quantity", "flexdyn", "reference / meaning"], rows))


def right_angle_section(ctx, m, results):
    peaks = m.peaks
    link = right_angle_figure(ctx, results["right_angle"], peaks)
    largest = max(peaks, key=lambda p: abs(p[2] - p[4]))
    return ("### Right-angle cantilever: histories beside the published peaks\n\n"
            f"![right-angle cantilever, u_z of tip and elbow]({link})\n\n"
            "tests/verification/models_dynamic/right_angle_cantilever.yaml as it is "
            f"({m.right_angle_elements} elements per leg, outputs every "
            f"{m.right_angle_every:g}). Squares: the first "
            "maxima and minima of REFERENCE.md 6 (Simo & Vu-Quoc 1988, digitised), bars: their "
            f"uncertainty +-{AMPLITUDE_TOLERANCE:g} in amplitude and +-{TIME_TOLERANCE:g} s in "
            f"time. The largest amplitude difference is the {largest[0]}: "
            f"{largest[2] - largest[4]:+.3f}.")


def notes_section(m, results):
    inv, dense, cant, right = m.inv, m.dense, m.cant, results["right_angle"]
    sci = common.sci
    tip_amplitude = (CANTILEVER_V0 * mode1(STEEL["length"])[0] / cant["omega_eb"]
                     / STEEL["length"])
    sample_error = (2 * math.pi / CANTILEVER_SAMPLES) ** 4 / 100  # (omega dt)^4 / 100
    notes = [
        "**Drift.** The largest deviation of a conserved quantity over the output times from "
        "its initial value (for the free flight: from its value at the end of the pulse), "
        "divided by a scale of the motion: the initial kinetic energy (torque-free body), the "
        "initial K + U (spinning beams), the largest kinetic energy (pendulum), the final "
        "kinetic energy (spin-up, hub), the largest K + U (free-flight energy.csv total), the "
        "norm of the initial value (angular momenta).",
        "**Bound steps x rtol.** The error test keeps each step's local error below about rtol "
        "relative to a state of order 1; a quantity that the exact solution conserves drifts "
        "at most by the sum of the local errors, the classical global bound of error-per-step "
        f"control (torque-free body: {inv['steps']} steps x {BODY_RTOL:g} = "
        f"{sci(inv['steps'] * BODY_RTOL)}). It is a loose bound; the tests also ask the drift "
        "to fall with rtol, which tells an integration error from a property of the model (the "
        "paper's inertia, whose drift does not fall).",
        "**Output sampling.** The result rows come from ARKODE's dense output (its Hermite "
        "interpolant between steps; docs/dynamics.md, \"The integrator\"), not from the steps "
        f"themselves: at fixed steps h = {dense[0][0]:g} the outputs inside steps are "
        f"{sci(dense[0][1])} off, the step ends {sci(dense[0][2])}, and the output error falls "
        f"at order {m.dense_order:.2f} against the steps' 6. Drifts and peaks are those of the "
        "outputs. The runs are the tests' models with the tests' output times, so the numbers "
        "are the ones the tests measure in-process; other output times would move the drifts "
        "within the interpolation error.",
        "**Cantilever frequency.** As in the test, the beam starts straight with the velocity "
        f"of the first mode (tip amplitude {tip_amplitude:.1e} L: linear response), so the tip "
        f"u_z crosses zero at t = 0, T/2 and T; {CANTILEVER_SAMPLES} outputs per period, each "
        "crossing the root of the cubic through the four samples around it (interpolation "
        f"error ~(omega dt)^4/100 = {sample_error:.0e} of a period), the half period the "
        "least-squares slope of the crossing times against their index. Euler-Bernoulli "
        "neglects shear: the Reissner beam converges to the shear-corrected frequency "
        f"({cant['shear']:+.3e} relative, first order from Rayleigh's quotient with the shear "
        "compliance). The lumped element rotary inertia rhoA l0^3/12 (paper eq 63) vanishes as "
        "l0^2, as does the discretisation error.",
        "**Free flight.** Linear momentum sum m v with lumped masses (paper eqs 62, 73); "
        "angular momentum about the origin sum x x m v + R J omega with J the lumped rotary "
        "inertia (eq 63), constant in the node axes for the conserving model. The pulse "
        f"switches off at t = {FREE_PULSE_END:g}, an output time, where the comparisons start.",
        "**Right-angle cantilever.** The published curves were digitised by others "
        f"(REFERENCE.md 6): about +-{AMPLITUDE_TOLERANCE:g} in amplitude and "
        f"+-{TIME_TOLERANCE:g} s in time, the tolerances of the check. A peak is the first "
        f"sample beyond {PEAK_THRESHOLD:g} that is the extreme within +-{PEAK_WINDOW:g} s, "
        "refined by the parabola through it and its neighbours "
        f"({right.stat('steps')} steps for t = 0..{right.times()[-1]:g}).",
        "**Paper inertia.** `inertia: paper` holds each element's lumped rotary inertia in its "
        "chord frame (eqs 63-69) while eq 72 has no dI/dt term, so kinetic energy is not "
        "conserved when the beam bends; its drift is the same at both tolerances (a property "
        "of the model, not an integration error).",
    ]
    return "### Notes\n\n" + "\n\n".join(f"{k + 1}. {n}" for k, n in enumerate(notes))


# case -> [(test file, "Suite.Name")]: tests/verification unless the path says otherwise
TESTS = [
    ("torque-free body: energy, angular momentum, flips",
     [("dynamics_rigid_body_test.cpp",
       "DynamicsRigidBody.ConservesEnergyAndMomentumThroughFlips")]),
    ("Rodrigues vs Euler parameters",
     [("dynamics_rigid_body_test.cpp", "DynamicsRigidBody.RodriguesAndEulerParametersAgree")]),
    ("torque-free body vs RK4",
     [("dynamics_rigid_body_test.cpp", "DynamicsRigidBody.MatchesIndependentRk4")]),
    ("dense output at fixed steps",
     [("dynamics_rigid_body_test.cpp", "DynamicsRigidBody.DenseOutputKeepsTheOrder")]),
    ("cantilever first bending frequency",
     [("dynamics_cantilever_frequency_test.cpp",
       "DynamicsCantilever.FirstBendingFrequencyConvergesToEulerBernoulli")]),
    ("free flight",
     [("dynamics_free_flight_test.cpp",
       "DynamicsFreeFlight.MomentumImpulseAndEnergyThroughTheProgram")]),
    ("observed order, tolerance sweep",
     [("dynamics_integrator_order_test.cpp", "DynamicsIntegratorOrder.ToleranceSweepOnSmallBeam")]),
    ("observed order, fixed steps",
     [("dynamics_integrator_order_test.cpp", "DynamicsIntegratorOrder.FixedStepsOnSmallBeam"),
      ("dynamics_integrator_order_test.cpp", "DynamicsIntegratorOrder.FixedStepsOnRigidBody")]),
    ("spin-up on a prescribed hub",
     [("dynamics_spin_up_test.cpp",
       "DynamicsSpinUp.HubFollowsTheProfileAndStiffeningBoundsTheTip")]),
    ("right-angle cantilever (the finer mesh with `FLEXDYN_LONG_TESTS=1`)",
     [("dynamics_right_angle_test.cpp", "DynamicsRightAngleCantilever.FirstPeaksMatchSimoVuQuoc"),
      ("dynamics_right_angle_test.cpp",
       "DynamicsRightAngleCantilever.FirstPeaksMatchSimoVuQuocFinerMesh")]),
    ("flexible pendulum under gravity",
     [("dynamics_gravity_energy_test.cpp",
       "DynamicsGravityEnergy.PendulumKeepsKineticPlusStrainMinusWork")]),
    ("conserving vs paper inertia",
     [("dynamics_inertia_model_test.cpp", "DynamicsInertiaModel.ConservingKeepsEnergyPaperDoesNot"),
      ("dynamics_inertia_model_test.cpp",
       "DynamicsInertiaModel.BothModelsAgreeForAlmostRigidSpin")]),
    ("failure paths",
     [("dynamics_failure_test.cpp", "DynamicsFailure.NonFiniteStateExitsOneAndKeepsTheRowsBefore"),
      ("dynamics_failure_test.cpp", "DynamicsFailure.FreeNodeWithoutMassExitsTwoNamingTheNode")]),
    ("hub with appendages (the example as written)",
     [("tests/examples/examples_test.cpp",
       "Examples.HubWithAppendagesBendsBackAndKeepsItsSymmetryAndEnergy")]),
]


def test_cell(ctx, tests):
    """`file`: `Suite.Name`, ... for one case; every name must be a TEST of its file (a
    renamed test must not leave the report pointing at nothing)."""
    by_file = {}
    for file, name in tests:
        path = file if "/" in file else "tests/verification/" + file
        suite, test = name.split(".")
        if not re.search(r"TEST\(\s*" + suite + r"\s*,\s*" + test + r"\s*\)",
                         ctx.read_repo_file(path)):
            raise common.CaseFailure(f"no test {name} in {path}")
        by_file.setdefault(file, []).append(f"`{name}`")
    return "; ".join(f"`{file}`: " + ", ".join(names) for file, names in by_file.items())


def tests_section(ctx):
    return ("### Dynamic cases and their tests\n\n"
            "Tests in tests/verification unless noted; their tolerances are named constants "
            "with their reasons.\n\n"
            + common.table(["case", "test"], [[case, test_cell(ctx, tests)]
                                              for case, tests in TESTS]))
