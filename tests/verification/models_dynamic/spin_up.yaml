# Spin-up of a cantilever on a driven hub (Kane, Ryan & Banerjee 1987, the case that a linear,
# modal model without geometric stiffening gets wrong; the paper's section 7, Example 2, is a
# spin-up of the same kind). Beam: L = 10, rhoA = 1.2 (rho 3000, A 4e-4), EI = 1.4e4
# (E 7e10, I 2e-7), EA = 2.8e7; first bending frequency 1.875104^2 sqrt(EI / (rhoA L^4)) =
# 3.80 rad/s. The hub node turns about z by the spin-up profile
#   angle = w_s/T (t^2/2 + (T/(2 pi))^2 (cos(2 pi t/T) - 1))  for t < T,  w_s (t - T/2) after,
# w_s = 6 rad/s (above the first bending frequency), T = 15 s; its translations are held.
# Expected (tests/verification/dynamics_spin_up_test.cpp): the hub follows the prescribed angle
# exactly, the tip deflection in the rotating frame stays bounded (|deflection| < 0.63, the
# quasi-static deflection of the non-rotating beam under the peak spin-up load), and
# energy.csv total = kinetic + strain - external_work stays constant (the work of the drive).
title: spin-up of a cantilever above its first bending frequency (Kane et al. 1987)
analysis: {type: dynamic, t_end: 17.0, rtol: 1.0e-6, atol: 1.0e-7}
sections:
  - {id: kane, EA: 2.8e7, GA2: 9.0e6, GA3: 9.0e6, GJ: 1.08e4, EI2: 1.4e4, EI3: 1.4e4,
     rhoA: 1.2, rhoJ: 1.2e-3, rhoI2: 6.0e-4, rhoI3: 6.0e-4}
nodes:
  - {id: hub, position: [0, 0, 0]}
  - {id: tip, position: [10, 0, 0]}
members:
  - {id: beam, section: kane, from: hub, to: tip, elements: 10, e2: [0, 1, 0]}
supports:
  - {node: hub, fix: translations}
prescribed:
  - node: hub
    rotation: {axis: [0, 0, 1],
               angle: "t < 15 ? 6/15*(t^2/2 + (15/(2*pi))^2*(cos(2*pi*t/15)-1)) : 6*(t - 15/2)"}
output: {every: 0.05, nodes: [hub, tip], elements: none, vtk: false}
