# A compound pendulum: a rigid bob hanging from a pivot, the pivot a stiff three-axis spring
# from the ground to a point of the bob at a distance L above its centre of gravity; 3 degrees
# of freedom (lateral, vertical, roll). With `side: -1` the spring's point lies L below the
# centre of gravity and a roll spring k_roll to the ground holds the bob up: an inverted
# pendulum on springs. The validation cases kinematics.pendulum.* (validation/src/cases/
# kinematics.rs) compare its sway frequency, with the m g L term of the exact rotation, and its
# large swings with the analytic pendulum (any mechanics text: the compound pendulum,
# omega^2 = m g L / (J + m L^2); the period of large swings by the complete elliptic integral).
# The numbers are chosen, not taken from a vehicle: a 100 kg bob, J = 2 kg m^2, L = 0.5 m.
# Frames and signs: NOTATION.md (x forward, y left, z up; SI units).
name: pendulum
description: >
  A compound pendulum (100 kg, J = 2 kg m^2, pivot 0.5 m above the centre of gravity) on a stiff
  spring pivot, swinging in roll; with side = -1, an inverted pendulum held by a roll spring.

parameters:
  m: 100                    # kg, bob mass
  J: 2                      # kg m^2, bob roll inertia about its centre of gravity
  L: 0.5                    # m, pivot distance from the centre of gravity
  side: 1                   # +1: pivot above the centre of gravity (hanging); -1: below (inverted)
  k_pivot: 1e8              # N/m, pivot spring in each direction (stiff: a pin)
  k_roll: 0                 # N m/rad, roll spring to the ground (inverted pendulum: > m g L)
  phi0: 0.1                 # rad, initial roll (the swing's amplitude)

bodies:
  - name: bob
    mass: m
    inertia: [J, J, J]
    position: [0, 0, 1.0]
    free: [y, z, roll]

elements:
  - {name: pivot, type: spring_damper, from: ground, to: {body: bob, at: [0, 0, side * L]},
     stiffness: [k_pivot, k_pivot, k_pivot]}
  - {name: roll_spring, type: torsion, from: ground, to: bob, axis: roll, stiffness: k_roll}

outputs:
  - {body: bob, quantity: displacement, direction: y}
  - {body: bob, quantity: displacement, direction: roll}

initial:
  bob.roll: phi0

simulation:
  duration: 10
  output_rate: 100
  integrator: bdf
  rtol: 1e-9
  atol: 1e-12
