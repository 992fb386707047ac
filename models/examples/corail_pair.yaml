# Two Corail coaches coupled (54 DOF): the vehicle of models/corail.yaml twice, the second
# coach 26.40 m behind the first, joined at the buffer height by a lateral and vertical
# spring-damper whose rates are ASSUMED (no public data; see the parameters). Everything else,
# with its sources, as in models/corail.yaml (docs/sources.md [Touati 2018], [Iwnicki 1998]).
# It shows a train starting on its track and running through it; it is not validated as a
# train (no longitudinal dynamics: the car bodies are fixed in x, as in the single coach).
# Frames and signs: NOTATION.md (x forward, y left, z up).
name: corail_pair
description: >
  Two SNCF Corail coaches on Y 32 bogies coupled (54 DOF) at 114 km/h on a synthetic German-low
  track filtered to 3-70 m, 1750 m under every wheelset after the run-in.

parameters:
  # ---- running
  V: 114 / 3.6             # m/s, the paper's measured run (section 3.3, constant 114 km/h)

  # ---- wheelsets (Touati et al. 2018, Table 1)
  m_w: 2000                # kg
  Iwx: 980                 # kg m^2, roll
  Iwy: 84                  # kg m^2, spin
  Iwz: 980                 # kg m^2, yaw
  r0: 0.445                # m, nominal rolling radius (also the axle height above rail)

  # ---- bogie frame (MBV1 substitute, Iwnicki 1998 Table 1 -- docs/sources.md [Iwnicki 1998])
  m_f: 2615                # kg
  Ifx: 1722                # kg m^2
  Ify: 1476                # kg m^2
  Ifz: 3067                # kg m^2
  h_f: 0.60                # m, frame CoG above rail

  # ---- car body (MBV1 substitute, Iwnicki 1998 Table 1 -- docs/sources.md [Iwnicki 1998])
  m_c: 32000               # kg
  Icx: 56800               # kg m^2
  Icy: 1.97e6              # kg m^2
  Icz: 1.97e6              # kg m^2
  h_c: 1.80                # m, car-body CoG above rail

  # ---- longitudinal and lateral geometry
  a: 19.0 / 2              # m, half bogie-centre distance: 19.00 m, Corail Vu 75-78
                           #   (docs/sources.md [Corail public data]) = MBV1
  c: 2.56 / 2              # m, half wheelbase: 2.56 m, Y 30/Y 32 family (unverified) = MBV1
  b1: 1.0                  # m, lateral semi-spacing of the primary suspension (MBV1)
  b2: 1.0                  # m, lateral semi-spacing of the secondary suspension (MBV1)
  h2: 0.8275               # m, secondary suspension height above rail (MBV1)
  h_stop: 0.65             # m, lateral bump-stop height above rail (MBV1)
  h_floor: 1.20            # m, floor height above rail for the comfort points: an assumption
                           #   (typical coach floor height; no Corail value found)

  # ---- primary suspension, per axlebox (MBV1; the doubtful c_x, c_y dampers left out, section 5)
  k1x: 31.391e6            # N/m
  k1y: 3.884e6             # N/m
  k1z: 1.220e6             # N/m
  c1z: 4e3                 # N s/m

  # ---- secondary suspension, per bogie side (MBV1)
  k2x: 160e3               # N/m
  k2y: 160e3               # N/m
  k2z: 430e3               # N/m
  c2y: 32e3                # N s/m
  c2z: 20e3                # N s/m
  k_arb: 940e3             # N m/rad, anti-roll bar; MBV1 does not say per bogie or per
                           #   vehicle: taken per bogie here (section 3 flag)
  stop_play: 0.025         # m, lateral bump-stop free play (MBV1)

  # ---- track and contact (Touati et al. 2018, section 2; EN 13715 wheelset, 1360 mm flange backs)
  gauge: 1.435             # m
  flange_back: 1.360       # m
  friction: 0.4            # wheel-rail friction for the Nadal limit (dry rail, docs/sources.md [Johnson 1985])
  run_in: 50               # m, irregularities faded in ahead of the leading wheelset (the
                           #   engine's default, docs/usage.md)
  section: 1750            # m, the measured section of Touati et al. 2018 (section 3.3)
  track_seed: 1            # random phases of the synthetic track (--set track_seed=7)

  # ---- coupling between the coaches: an ASSUMPTION, no source (this model exists to show
  #      that a train starts and runs; it is not a validated train model)
  L_car: 26.40             # m, length over buffers of a Corail coach (docs/sources.md
                           #   [Corail public data]): the distance between the car centres
  h_coupler: 1.065         # m, buffer and coupler height above rail (UIC 527-1 upper value)
  k_cy: 1.0e6              # N/m, lateral coupling stiffness (assumed)
  k_cz: 1.0e6              # N/m, vertical coupling stiffness (assumed)
  c_cy: 20e3               # N s/m, lateral coupling damping (assumed)
  c_cz: 20e3               # N s/m, vertical coupling damping (assumed)

speed: V

templates:
  # A Y 32 bogie: frame and two wheelsets, primary suspension per axlebox, wheel-rail contact
  # per wheelset, secondary suspension, anti-roll bar and lateral bump stop to the car body.
  # `x` is the bogie centre's longitudinal position.
  # A Corail coach: car body and two Y 32 bogies.
  coach:
    bodies:
      - name: carbody
        mass: m_c
        inertia: [Icx, Icy, Icz]
        position: [0, 0, h_c]
        free: [y, z, roll, pitch, yaw]
    instances:
      - {name: front, template: bogie, parameters: {x: a}}
      - {name: rear, template: bogie, parameters: {x: -a}}

  bogie:
    parameters:
      x: 0
    bodies:
      - name: frame
        mass: m_f
        inertia: [Ifx, Ify, Ifz]
        position: [x, 0, h_f]
        free: [y, z, roll, pitch, yaw]
      - name: ws1                 # leading wheelset of the bogie
        mass: m_w
        inertia: [Iwx, Iwy, Iwz]
        position: [x + c, 0, r0]
        free: [y, roll, yaw]
        prescribed: {z: track}
        spin: rolling
      - name: ws2                 # trailing wheelset
        mass: m_w
        inertia: [Iwx, Iwy, Iwz]
        position: [x - c, 0, r0]
        free: [y, roll, yaw]
        prescribed: {z: track}
        spin: rolling
    elements:
      # primary suspension: one three-axis spring-damper per axlebox
      - {name: primary_1l, type: spring_damper, from: {body: ws1, at: [0, b1, 0]},
         to: {body: frame, at: [c, b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      - {name: primary_1r, type: spring_damper, from: {body: ws1, at: [0, -b1, 0]},
         to: {body: frame, at: [c, -b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      - {name: primary_2l, type: spring_damper, from: {body: ws2, at: [0, b1, 0]},
         to: {body: frame, at: [-c, b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      - {name: primary_2r, type: spring_damper, from: {body: ws2, at: [0, -b1, 0]},
         to: {body: frame, at: [-c, -b1, r0 - h_f]},
         stiffness: [k1x, k1y, k1z], damping: [0, 0, c1z]}
      # secondary suspension: flexicoil spring and lateral and vertical dampers per side
      - {name: secondary_l, type: spring_damper,
         from: {body: frame, at: [0, b2, h2 - h_f]},
         to: {body: carbody, at: [x, b2, h2 - h_c]},
         stiffness: [k2x, k2y, k2z], damping: [0, c2y, c2z]}
      - {name: secondary_r, type: spring_damper,
         from: {body: frame, at: [0, -b2, h2 - h_f]},
         to: {body: carbody, at: [x, -b2, h2 - h_c]},
         stiffness: [k2x, k2y, k2z], damping: [0, c2y, c2z]}
      - {name: anti_roll, type: torsion, from: frame, to: carbody, axis: roll, stiffness: k_arb}
      # lateral bump stop: 25 mm free play, then MBV1's force table (compression beyond the
      # play [m], force [N]: 600 N at 30 mm ... 230 kN at 65 mm)
      - {name: lateral_stop, type: bump_stop, direction: y, clearance: stop_play,
         from: {body: frame, at: [0, 0, h_stop - h_f]},
         to: {body: carbody, at: [x, 0, h_stop - h_c]},
         table: [[0.005, 600], [0.010, 1760], [0.015, 3730], [0.020, 6870], [0.025, 11580],
                 [0.030, 17170], [0.035, 29200], [0.040, 230000]]}
      # wheel-rail contact (Touati et al. 2018, section 2): S1002 on 54E1 inclined 1:20, Kalker linear creep,
      # wheelset vertical following the track with the loads from its vertical equilibrium
      - {name: contact1, type: wheel_rail, wheelset: ws1, wheel: S1002, rail: 54E1,
         inclination: "1:20", gauge: gauge, flange_back: flange_back, radius: r0,
         creep: kalker_linear, friction: friction, normal: track}
      - {name: contact2, type: wheel_rail, wheelset: ws2, wheel: S1002, rail: 54E1,
         inclination: "1:20", gauge: gauge, flange_back: flange_back, radius: r0,
         creep: kalker_linear, friction: friction, normal: track}

instances:
  - {name: car1, template: coach}
  - {name: car2, template: coach, offset: [-L_car, 0, 0]}

elements:
  - {name: coupler, type: spring_damper,
     from: {body: car1.carbody, at: [-L_car / 2, 0, h_coupler - h_c]},
     to: {body: car2.carbody, at: [L_car / 2, 0, h_coupler - h_c]},
     stiffness: [0, k_cy, k_cz], damping: [0, c_cy, c_cz]}

outputs:
  - {body: car1.front.ws1, quantity: displacement, direction: y}
  - {body: car2.rear.ws2, quantity: displacement, direction: y}
  - {body: car1.carbody, quantity: displacement, direction: y}
  - {body: car2.carbody, quantity: displacement, direction: y}
  - {name: car1_floor_ay, body: car1.carbody, quantity: acceleration, direction: y, at: [0, 0, h_floor - h_c]}
  - {name: car2_floor_ay, body: car2.carbody, quantity: acceleration, direction: y, at: [0, 0, h_floor - h_c]}
  - {name: car1_floor_az, body: car1.carbody, quantity: acceleration, direction: z, at: [0, 0, h_floor - h_c]}
  - {name: car2_floor_az, body: car2.carbody, quantity: acceleration, direction: z, at: [0, 0, h_floor - h_c]}
  - {element: coupler, channel: force.y}
  - {element: car1.front.contact1, channel: left.N}
  - {element: car1.front.contact1, channel: right.N}
  - {element: car2.rear.contact2, channel: left.N}
  - {element: car2.rear.contact2, channel: right.N}

track:
  spectrum: german-low     # as models/corail.yaml
  seed: track_seed
  # m: the run-in, 1750 m under every wheelset, the train's wheelset spread (twice) and the
  # record's 20 m end taper
  length: run_in + section + 2 * (L_car + 2 * (a + c)) + 20 + 1
  dx: 0.25
  band: [3, 70]
  start: L_car + a + c + 0.5   # m: the rear wheelset of the second coach starts on the record
  run_in: run_in

simulation:
  # s: until the rear wheelset has run 1750 m after the run-in
  duration: (run_in + L_car + 2 * (a + c) + section) / V
  output_rate: 200
  integrator: dopri5       # as models/corail.yaml
  rtol: 1e-4
  atol: 1e-5

analysis:
  channels: [car1_floor_ay, car2_floor_ay, car1_floor_az, car2_floor_az]
  lowpass_hz: 10
  comfort:
    - {name: car1 floor centre, y: car1_floor_ay, z: car1_floor_az}
    - {name: car2 floor centre, y: car2_floor_ay, z: car2_floor_az}
  time_plots:
    - {title: "Lateral displacement of the leading and the last wheelset", file: lateral, channels: [car1.front.ws1.y, car2.rear.ws2.y]}
