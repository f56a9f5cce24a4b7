"""The implicit integrator's part of tools/verification_report (`integrator: esdirk`, fixed
`step`): the stiff steel cantilever against the explicit integrator, the observed order of the
fixed-step runs, the energy they dissipate, and the right-angle cantilever of REFERENCE.md 6
against the published peaks. `sections(ctx)` returns markdown with headings from `###`.

The same cases, with tolerances, are tests/verification/dynamics_implicit_test.cpp.
"""

import math

import common
import dynamic_cases
from static_cases import wrap

PREFIX = "implicit_"

# The 1 m steel cantilever of docs/performance.md, clamped, gravity applied at t = 0.
CANTILEVER_ELEMENTS = 16
CANTILEVER_T_END = 0.2
CANTILEVER_EVERY = 0.002
CANTILEVER_STEPS = (2.0e-3, 1.0e-3, 5.0e-4, 2.5e-4)
# Right-angle cantilever (REFERENCE.md 6): a fixed step resolving the first modes (periods of
# several seconds) with 20 to 100 steps per period of the fastest mode of interest.
RIGHT_ANGLE_STEP = 0.02


def cantilever_yaml(integrator, step=None):
    """The steel cantilever; explicit runs keep the default tolerances and adaptive steps."""
    keys = f"integrator: {integrator}" + (f", step: {step!r}" if step else "")
    return f"""title: steel cantilever under gravity ({integrator})
analysis: {{type: dynamic, t_end: {CANTILEVER_T_END!r}, {keys}}}
gravity: [0, 0, -9.81]
sections:
  - id: rod
    material: {{E: 2.1e11, nu: 0.3, rho: 7850}}
    shape: {{circle: {{radius: 0.01}}}}
nodes:
  - {{id: root, position: [0, 0, 0]}}
  - {{id: tip, position: [1, 0, 0]}}
members:
  - {{id: rod, section: rod, from: root, to: tip, elements: {CANTILEVER_ELEMENTS}}}
supports:
  - {{node: root, fix: all}}
output: {{every: {CANTILEVER_EVERY!r}, nodes: [tip], elements: none, vtk: false}}
"""


def right_angle_yaml(ctx):
    """models_dynamic/right_angle_cantilever.yaml with the implicit integrator and a fixed step."""
    text = ctx.read_repo_file("tests/verification/models_dynamic/right_angle_cantilever.yaml")
    old = "atol: 1.0e-8}"
    if old not in text:
        raise common.CaseFailure("right_angle_cantilever.yaml: its analysis line has changed")
    return text.replace(old, f"atol: 1.0e-8, integrator: esdirk, step: {RIGHT_ANGLE_STEP!r}}}")


def step_name(h):
    return f"cantilever_esdirk_{h:g}"


def models(ctx):
    out = {"cantilever_verner": cantilever_yaml("verner")}
    for h in CANTILEVER_STEPS:
        out[step_name(h)] = cantilever_yaml("esdirk", h)
    out["right_angle_esdirk"] = right_angle_yaml(ctx)
    return out


def tip_uz(result):
    return result.at(CANTILEVER_T_END, "tip")["uz"]


def history_error(result, reference):
    """Largest |u_z - u_z,ref| of the tip over the output times, over the largest |u_z,ref|."""
    ref = {r["time"]: r["uz"] for r in reference.history("tip")}
    diff = max(abs(r["uz"] - ref[r["time"]]) for r in result.history("tip"))
    return diff / max(abs(v) for v in ref.values())


def energy_change(result):
    """Largest |total - total(0)| over the output times, over the largest kinetic + strain."""
    rows = result.energy()
    scale = max(r["kinetic"] + r["strain"] for r in rows)
    return max(abs(r["total"] - rows[0]["total"]) for r in rows) / scale, rows[-1]["total"]


def cantilever_rows(results):
    """Table rows and the measured numbers of the cantilever study."""
    ref = results["cantilever_verner"]
    uz_ref = tip_uz(ref)
    rows = [["verner (adaptive, rtol 1e-6, atol 1e-9)", f"{ref.stat('steps')}",
             f"{ref.stat('rhs_evaluations')}", "-", f"{uz_ref:.6e}", "reference", "-",
             f"{energy_change(ref)[0]:.1e}"]]
    errors, halving = [], []
    for k, h in enumerate(CANTILEVER_STEPS):
        r = results[step_name(h)]
        err = history_error(r, ref)
        errors.append(err)
        finer = (history_error(r, results[step_name(CANTILEVER_STEPS[k + 1])])
                 if k + 1 < len(CANTILEVER_STEPS) else None)
        if finer is not None:
            halving.append(finer)
        change, last = energy_change(r)
        rows.append([f"esdirk, step {h:g}", f"{r.stat('steps')}", f"{r.stat('rhs_evaluations')}",
                     f"{r.stat('newton_iterations')} / {r.stat('jacobian_evaluations')}",
                     f"{tip_uz(r):.6e}", f"{err:.1e}",
                     "-" if finer is None else f"{finer:.1e}",
                     f"{change:.1e} ({'loss' if last < 0 else 'gain'})"])
    orders = [math.log(halving[k] / halving[k + 1]) / math.log(2.0)
              for k in range(len(halving) - 1)]
    return rows, errors, halving, orders


def right_angle_rows(result):
    """The first peaks of tip and elbow against REFERENCE.md 6 (dynamic_cases' definitions)."""
    rows = []
    for what, _, got_value, got_time, value, time in dynamic_cases.right_angle_peaks(result):
        ok = (abs(got_value - value) <= dynamic_cases.AMPLITUDE_TOLERANCE
              and abs(got_time - time) <= dynamic_cases.TIME_TOLERANCE)
        rows.append([what, f"{got_value:+.3f} at t = {got_time:.2f}",
                     f"{value:+.2f} at t = {time:.2f}",
                     f"{got_value - value:+.3f}, {got_time - time:+.2f} s"
                     + dynamic_cases.verdict(ok)])
    return rows


def cantilever_figure(ctx, results):
    """Tip u_z of the explicit and the fixed-step implicit runs."""
    plt = common.pyplot()
    fig, ax = plt.subplots(figsize=(8.0, 4.5))
    ref = results["cantilever_verner"].history("tip")
    ax.plot([r["time"] for r in ref], [1e3 * r["uz"] for r in ref], color="black", linewidth=2.5,
            label="verner (adaptive), reference")
    for h, style in zip(CANTILEVER_STEPS, ("--", "-.", ":", (0, (5, 1, 1, 1)))):
        rows = results[step_name(h)].history("tip")
        ax.plot([r["time"] for r in rows], [1e3 * r["uz"] for r in rows], linestyle=style,
                label=f"esdirk, step {h:g} s")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tip u_z [mm]")
    ax.set_title(f"steel cantilever, {CANTILEVER_ELEMENTS} elements, gravity from t = 0")
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    path, link = ctx.figure(PREFIX + "cantilever")
    common.save_figure(fig, path)
    return link


IMPLICIT = "dynamics_implicit_test.cpp"
TESTS = [
    ("observed order 4 with fixed steps (small beam, rigid body)",
     [(IMPLICIT, "DynamicsImplicit.FixedStepOrderOnSmallBeam"),
      (IMPLICIT, "DynamicsImplicit.FixedStepOrderOnRigidBody")]),
    ("stiff steel cantilever: large steps, agreement with verner, convergence",
     [(IMPLICIT, "DynamicsImplicit.StiffCantileverTakesLargeStepsAndConverges")]),
    ("stiff steel cantilever: adaptive steps of the fixed step's order",
     [(IMPLICIT, "DynamicsImplicit.AdaptiveStepsOnTheStiffCantileverAreOfTheFixedStepsOrder")]),
    ("energy: a resolved motion keeps it, large steps damp the unresolved modes",
     [(IMPLICIT, "DynamicsImplicit.ResolvedPendulumKeepsItsEnergyToTheTolerance"),
      (IMPLICIT, "DynamicsImplicit.LargeStepsDampTheUnresolvedModes")]),
    ("right-angle cantilever against Simo & Vu-Quoc",
     [(IMPLICIT, "DynamicsImplicit.RightAngleCantileverMatchesSimoVuQuoc")]),
    ("band order of the state: same results, narrow band",
     [(IMPLICIT, "DynamicsImplicit.BandwidthOrderGivesTheResultsOfTheModelOrder"),
      ("tests/system/dynamics_test.cpp", "DynamicSystem.BandwidthOrderPermutesTheNodeBlocks"),
      ("tests/system/dynamics_test.cpp",
       "DynamicSystem.RightHandSideIsIndependentOfTheStateOrder")]),
    ("Newton failure: exit 1 with the advice",
     [(IMPLICIT, "DynamicsImplicit.StepTooLargeForNewtonExitsOneWithTheAdvice")]),
]


def sections(ctx):
    """The markdown of the implicit-integrator cases (headings from ###)."""
    ran = ctx.run_all({PREFIX + k: v for k, v in models(ctx).items()})
    results = {k[len(PREFIX):]: v for k, v in ran.items()}
    rows, errors, halving, orders = cantilever_rows(results)
    link = cantilever_figure(ctx, results)
    ra = results["right_angle_esdirk"]
    explicit_steps = results["cantilever_verner"].stat("steps")
    implicit_steps = results[step_name(1.0e-3)].stat("steps")
    text = [
        "### The implicit integrator",
        wrap(
            "`integrator: esdirk` with a fixed `step` (docs/dynamics.md, \"The implicit "
            "integrator\"). The 1 m steel cantilever of docs/performance.md (radius 0.01 m, "
            f"{CANTILEVER_ELEMENTS} elements, clamped, gravity from t = 0) to t = "
            f"{CANTILEVER_T_END:g} s: the explicit integrator's steps are bound by the stiffest "
            f"element mode ({explicit_steps} steps), the implicit one's are not "
            f"({implicit_steps} steps of 1e-3 s). Error: the largest difference of the tip u_z "
            "from the explicit run's over the output times (every "
            f"{CANTILEVER_EVERY:g} s), over the largest |u_z|. Energy: the largest "
            "change of energy.csv's total over the largest kinetic + strain energy."),
        common.table(["run", "steps", "right-hand sides", "Newton iterations / Jacobians",
                      f"tip u_z at t = {CANTILEVER_T_END:g} [m]", "vs verner",
                      "vs half the step", "energy change"], rows),
        wrap(
            "Against the explicit run the difference is " + ", ".join(f"{e:.1e}" for e in errors)
            + " of the amplitude for the four steps, and against the run with half the step "
            + ", ".join(f"{e:.1e}" for e in halving) + " (observed order "
            + ", ".join(f"{p:.2f}" for p in orders) + "). The convergence is irregular and "
            "below the method's order 4: the sudden load excites the fast axial and shear modes, "
            "and as the step shrinks more of them are resolved instead of damped, which changes "
            "the solution by more than the truncation error of the resolved bending motion "
            "(the smooth problem of `DynamicsImplicit` shows the full order). From step 1e-3 on "
            f"the tip history is within {max(errors[1:]):.1e} of the explicit one. The energy "
            "change is the "
            "numerical damping of the modes the step does not resolve, the price of "
            "L-stability; it falls with the step."),
        f"![steel cantilever: explicit and implicit tip histories]({link})",
        wrap(
            "The right-angle cantilever of REFERENCE.md 6 (models_dynamic/"
            f"right_angle_cantilever.yaml, 10 elements per leg) with `integrator: esdirk, step: "
            f"{RIGHT_ANGLE_STEP:g}`: {ra.stat('steps')} steps, {ra.stat('newton_iterations')} "
            f"Newton iterations, {ra.stat('jacobian_evaluations')} Jacobians, "
            f"{ra.stat('rhs_evaluations')} right-hand sides. This frame is not stiff (EA / EI = "
            "1e3 per unit length squared), so both integrators are practical on it; the run "
            "shows that the implicit one reproduces the published motion."),
        common.table(["point", "flexdyn (esdirk)", "published", "difference (tolerance +-0.5, "
                      "+-1 s)"], right_angle_rows(ra)),
        "The implicit integrator's tests (tests/verification unless noted):",
        common.table(["case", "test"], [[case, dynamic_cases.test_cell(ctx, tests)]
                                        for case, tests in TESTS]),
    ]
    return "\n\n".join(text) + "\n"
