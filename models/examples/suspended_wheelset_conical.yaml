# A coned wheelset held by longitudinal and lateral primary springs to a frame that moves
# along the track at the running speed (a "fixed" frame, the ground of the track frame T):
# Wickens' suspended wheelset, the simplest system with a linear critical speed
# (Wickens, "Fundamentals of Rail Vehicle Dynamics", Swets & Zeitlinger 2003, ch. 4; Iwnicki
# (ed.), "Handbook of Railway Vehicle Dynamics", CRC 2006, ch. 8 "Stability"). Below the
# critical speed the kinematic (hunting) mode is damped by the creep forces, above it grows.
# `engine stability models/examples/suspended_wheelset_conical.yaml` finds it; the
# validation case stability.critical_speed compares it with the Routh–Hurwitz boundary of the
# hand-derived 2-DOF equations.
#
# Geometry as models/examples/klingel_wheelset.yaml: cones λ = 0.05 on 54E1 1:20.
# The stiffnesses are not those of a particular vehicle: they are chosen (before any
# comparison) so that the critical speed falls inside the default sweep 50–300 km/h;
# they are of the order of a soft primary suspension (compare the Manchester benchmark
# vehicle's primary springs, Iwnicki 1998 Table 1 -- docs/sources.md [Iwnicki 1998]).
# Frames and signs: NOTATION.md.
name: suspended_wheelset_conical
description: >
  Coned wheelset (λ = 0.05) on 54E1 1:20 with Kalker linear creep, held to a frame moving
  with the track by longitudinal and lateral springs at the axleboxes.

parameters:
  V: 160 / 3.6      # m/s, running speed (Touati et al. 2018, Table 1 speed)
  r0: 0.445         # m, nominal rolling radius, Touati et al. 2018, Table 1
  m_w: 2000         # kg, wheelset mass, Touati et al. 2018, Table 1
  Iwx: 980          # kg m^2, roll inertia, Touati et al. 2018, Table 1
  Iwy: 84           # kg m^2, spin inertia, Touati et al. 2018, Table 1
  Iwz: 980          # kg m^2, yaw inertia, Touati et al. 2018, Table 1
  flange_back: 1.360  # m, EN 13715 (taping lines 1500 mm apart)
  gauge: 1.435        # m, nominal gauge (EN 13848-1)
  d_ab: 1.0         # m, lateral half-distance of the axlebox springs (chosen)
  k_x: 5.0e5        # N/m, longitudinal stiffness per axlebox (chosen): yaw 2 k_x d_ab^2
  k_y: 2.5e5        # N/m, lateral stiffness per axlebox (chosen)

speed: V

bodies:
  - name: ws
    mass: m_w
    inertia: [Iwx, Iwy, Iwz]
    position: [0, 0, r0]
    free: [y, roll, yaw]
    prescribed: {z: track}
    spin: rolling

elements:
  - name: axlebox_left
    type: spring_damper
    from: ground
    to: {body: ws, at: [0, d_ab, 0]}
    stiffness: [k_x, k_y, 0]
  - name: axlebox_right
    type: spring_damper
    from: ground
    to: {body: ws, at: [0, -d_ab, 0]}
    stiffness: [k_x, k_y, 0]
  - name: contact
    type: wheel_rail
    wheelset: ws
    wheel: cone(0.05)     # pure cone λ = 0.05, ±60 mm about the taping line (no flange)
    rail: 54E1            # EN 13674-1, built in
    inclination: "1:20"
    gauge: gauge
    flange_back: flange_back
    radius: r0
    creep: kalker_linear  # Kalker's linear theory (docs/sources.md [Kalker 1967])
    normal: track
    derailment: none      # no flange: Y/Q has no meaning here

outputs:
  - {body: ws, quantity: displacement, direction: y}
  - {body: ws, quantity: displacement, direction: roll}
  - {body: ws, quantity: displacement, direction: yaw}

initial:
  ws.y: 0.002
  ws.yaw: 0

simulation:
  duration: 3
  output_rate: 200
  integrator: bdf
  rtol: 1e-7
  atol: 1e-10
