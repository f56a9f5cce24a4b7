#!/usr/bin/python3
"""The worked example of docs/python.md: build, edit, run and read a model from Python.

A steel cantilever (1 m, radius 10 mm) built from a dictionary: its static tip deflection
under a small tip load against beam theory, P L^3 / (3 EI), for three Young's moduli (the eight
one-point-integrated elements are softer than that by 1 / (4 n^2) = 0.4 %, shear adds 0.02 %,
so the ratio is 0.9963 whatever E is); then the
same rod released under gravity, its tip's time history from the results; then the paper's
45-degree bend loaded from its model file. Run it with the package on the path:

    PYTHONPATH=build/python /usr/bin/python3 python/examples/cantilever_study.py
"""

import math
import pathlib

import flexdyn

LENGTH, RADIUS, LOAD = 1.0, 0.01, 10.0  # m, m, N

model = flexdyn.Model.from_dict(
    {
        "title": "steel cantilever, tip load",
        "analysis": {"type": "static", "steps": 1},
        "sections": [
            {
                "id": "rod",
                "material": {"E": 2.1e11, "nu": 0.3, "rho": 7850},
                "shape": {"circle": {"radius": RADIUS}},
            }
        ],
        "nodes": [
            {"id": "root", "position": [0, 0, 0]},
            {"id": "tip", "position": [LENGTH, 0, 0]},
        ],
        "members": [{"id": "rod", "section": "rod", "from": "root", "to": "tip", "elements": 8}],
        "supports": [{"node": "root", "fix": "all"}],
        "loads": [{"node": "tip", "force": [0, 0, -LOAD]}],
        "output": {"vtk": False},
    },
    name="cantilever",
)
print(model.summary())  # nodes, elements, dofs, mass, length as `flexdyn check` prints them

# Statics: the tip deflection for three materials, each an edit by key path.
for E in [7.0e10, 1.1e11, 2.1e11]:
    model.set("sections.rod.material.E", E)
    results = flexdyn.run(model)
    deflection = -results.node("tip")["uz"][-1]  # the last load step: the full load
    EI = E * math.pi * RADIUS**4 / 4
    theory = LOAD * LENGTH**3 / (3 * EI)
    print(f"E = {E:.3g} Pa: tip deflection {deflection * 1e3:.4f} mm, beam theory "
          f"{theory * 1e3:.4f} mm, ratio {deflection / theory:.4f}")
    assert abs(deflection / theory - 0.9963) < 1e-4

# Dynamics: released under gravity, the tip swings about the static deflection.
model.update(
    {
        "analysis": {"type": "dynamic", "t_end": 0.1, "integrator": "esdirk", "step": 1.0e-3},
        "gravity": [0, 0, -9.81],
        "loads": [],
        "output": {"every": 0.002, "nodes": ["tip"], "vtk": False},
    }
)
results = flexdyn.run(model)
tip = results.node("tip")
lowest = tip["uz"].min()
print(f"released under gravity: {len(tip)} outputs, lowest tip at {lowest * 1e3:.3f} mm at "
      f"t = {tip['time'][tip['uz'].argmin()]:.3f} s; {results.summary['steps']} steps")
energy = results.energy
print(f"energy balance: total from {energy['total'][0]:.3g} to {energy['total'][-1]:.3g} J")

# A model file, with its results in pandas when pandas is there.
bend = flexdyn.load(pathlib.Path(__file__).resolve().parents[2] / "examples" / "bend45.yaml")
results = flexdyn.run(bend)
x, y, z = (results.node("tip")[c][-1] for c in "xyz")
print(f"45-degree bend, tip at full load: ({x:.2f}, {y:.2f}, {z:.2f})")
try:
    frames = results.to_pandas()
    print(frames["nodes"].query("node == 'tip'")[["time", "ux", "uy", "uz"]].tail(3))
except ImportError as error:
    print(error)
