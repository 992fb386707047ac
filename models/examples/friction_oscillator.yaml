# A mass on a spring against dry friction: the Coulomb oscillator. Released from rest at
# x0, it swings with the undamped period 2π √(m/k) while its amplitude falls by 4 F_c / k
# every cycle (a straight-line envelope, not an exponential one), and it stops inside the
# dead band |y| ≤ F_c / k (J. P. Den Hartog, Mechanical Vibrations, 4th ed., McGraw-Hill
# 1956, § 8.2; docs/sources.md [Den Hartog 1956]). The friction element is Dahl's law with
# a stick stiffness 1000 times the spring's, so its pre-sliding displacement F_c / k_s is
# 1/1000 of the dead band. The validation case friction.den_hartog.coulomb_decay compares
# the engine's extrema with that hand calculation; models/examples/hysteresis_oscillator.yaml
# is the same oscillator written as one tabulated element with hysteresis.
#
# Values chosen for the check (no particular vehicle): m = 1000 kg, k = 100 kN/m
# (1.59 Hz), F_c = 200 N (a decrement of 8 mm per cycle), released at 51 mm, so that it
# stops 1 mm off centre after 13 half cycles. The case friction.dahl.constant_rate sets a
# huge mass moving at v0 without the spring: the friction force then follows Dahl's
# closed form F_c (1 − exp(−k_s v0 t / F_c)).
# Frames and signs: NOTATION.md (x forward, y left, z up; SI units).
name: friction_oscillator
description: >
  A 1000 kg mass on a 100 kN/m lateral spring against 200 N of dry friction, released 51 mm
  off centre: the amplitude falls linearly by 8 mm per cycle.

parameters:
  m: 1000                   # kg
  k: 100e3                  # N/m, the spring
  F_c: 200                  # N, slip force
  k_s: 1000 * k             # N/m, stick stiffness of the friction
  y0: 0.051                 # m, release position
  v0: 0                     # m/s, initial velocity

bodies:
  - name: mass
    mass: m
    inertia: [10, 10, 10]
    free: [y]

elements:
  - {name: spring, type: spring_damper, from: ground, to: mass, stiffness: [0, k, 0]}
  - {name: slider, type: friction, from: ground, to: mass, direction: y,
     slip_force: F_c, stick_stiffness: k_s}

outputs:
  - {body: mass, quantity: displacement, direction: y}
  - {element: slider, quantity: force, direction: y}

initial:
  mass.y: y0

initial_velocity:
  mass.y: v0

simulation:
  duration: 6
  output_rate: 1000
