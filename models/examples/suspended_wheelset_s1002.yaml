# models/examples/suspended_wheelset_conical.yaml with S1002 wheels (EN 13715) instead of
# cones: the same wheelset and axlebox springs on 54E1 rails inclined 1:20, gauge 1435 mm.
# Above its linear critical speed the hunting grows until flange contact bounds it in a
# limit cycle; `engine stability MODEL --ramp 100:10:300` carries that limit cycle down in
# speed to find the nonlinear critical speed (where it collapses). Every number is that of
# the conical model (see its comments and sources) except the axlebox stiffnesses: S1002 on
# 54E1 1:20 has a far lower equivalent conicity at small amplitude than the cones, and with
# the conical model's springs its linear critical speed lies above 300 km/h; softer springs
# (chosen, not a particular vehicle) bring it to about 200 km/h.
# Frames and signs: NOTATION.md.
name: suspended_wheelset_s1002
description: >
  S1002 wheelset on 54E1 1:20 with Kalker linear creep, held to a frame moving with the
  track by longitudinal and lateral springs at the axleboxes.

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
  k_x: 5.0e4        # N/m, longitudinal stiffness per axlebox (chosen): yaw 2 k_x d_ab^2
  k_y: 5.0e4        # N/m, lateral stiffness per axlebox (chosen)
  # Vertical load carried by each axlebox (chosen): with the wheelset's own weight an axle
  # load of about 16 t, typical of a passenger coach; without it a single wheelset's 10 kN
  # wheel loads let the flange climb at once in the limit cycle.
  P_ab: 70.0e3      # N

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
    preload: [0, 0, -P_ab]
  - name: axlebox_right
    type: spring_damper
    from: ground
    to: {body: ws, at: [0, -d_ab, 0]}
    stiffness: [k_x, k_y, 0]
    preload: [0, 0, -P_ab]
  - name: contact
    type: wheel_rail
    wheelset: ws
    wheel: S1002          # EN 13715, built in: flange contact bounds the hunting (limit cycle)
    rail: 54E1            # EN 13674-1, built in
    inclination: "1:20"
    gauge: gauge
    flange_back: flange_back
    radius: r0
    creep: shen_hedrick_elkins  # Kalker linear, saturated at μN (Shen, Hedrick & Elkins 1983, docs/sources.md): bounds the flange forces
    friction: 0.4         # dry rail (docs/sources.md [Johnson 1985], material data)
    normal: track
    derailment: none      # the stepped ramp measures the limit cycle; no stop on Y/Q
    stop_on_lift_off: false  # flange impacts of the limit cycle may unload a wheel briefly

outputs:
  - {body: ws, quantity: displacement, direction: y}
  - {body: ws, quantity: displacement, direction: roll}
  - {body: ws, quantity: displacement, direction: yaw}

initial:
  ws.y: 0.004
  ws.yaw: 0

simulation:
  duration: 3
  output_rate: 200
  integrator: bdf
  rtol: 1e-7
  atol: 1e-10
