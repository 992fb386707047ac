# The Coulomb oscillator of models/examples/friction_oscillator.yaml written as one tabulated
# element with hysteresis: a loading curve k y + F_c (followed while y grows) above an
# unloading curve k y − F_c (followed while it falls). The element splits them into their
# mean, the spring k y, and a dry friction of half their difference, F_c, reached through
# the transition stiffness k_s; so the amplitude falls by 4 F_c / k per cycle as in Den
# Hartog's Coulomb oscillator (J. P. Den Hartog, Mechanical Vibrations, 4th ed., 1956,
# § 8.2; docs/sources.md [Den Hartog 1956]): validation case
# friction.den_hartog.hysteresis_curves.
#
# Values chosen for the check (no particular vehicle): as friction_oscillator.yaml.
# Frames and signs: NOTATION.md (x forward, y left, z up; SI units). Table rows are
# [deflection m, tension force N]: the force on the mass is minus the table's value.
name: hysteresis_oscillator
description: >
  A 1000 kg mass on a tabulated element whose loading and unloading curves are 100 kN/m × y
  ± 200 N, released 51 mm off centre.

parameters:
  m: 1000                   # kg
  k: 100e3                  # N/m, slope of both curves
  F_c: 200                  # N, half the gap between the curves
  k_s: 1000 * k             # N/m, transition stiffness after a reversal
  y0: 0.051                 # m, release position

bodies:
  - name: mass
    mass: m
    inertia: [10, 10, 10]
    free: [y]

elements:
  - {name: curves, type: tabulated, from: ground, to: mass, direction: y,
     force_deflection: [[-0.1, -0.1 * k + F_c], [0.1, 0.1 * k + F_c]],
     unloading: [[-0.1, -0.1 * k - F_c], [0.1, 0.1 * k - F_c]],
     stick_stiffness: k_s}

outputs:
  - {body: mass, quantity: displacement, direction: y}
  - {element: curves, quantity: force, direction: y}

initial:
  mass.y: y0

simulation:
  duration: 6
  output_rate: 1000
