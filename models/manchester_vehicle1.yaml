# Manchester Benchmark Vehicle 1 (S. Iwnicki (1998), Manchester benchmarks for rail vehicle
# simulation, Vehicle System Dynamics 30(3-4):295-313): a passenger coach on two bogies with
# coil-spring primary and airspring-like secondary suspension. 27 degrees of freedom with the
# same topology as models/corail.yaml: car body and bogie frames in y, z, roll, pitch, yaw;
# wheelsets in y, roll, yaw following the track vertically.
#
# Parameters: Iwnicki's Table 1 from two public transcriptions that agree where they overlap
# (docs/sources.md [Iwnicki 1998], [TTB-2D], [MBV1 MATLAB transcription]; not checked against
# the original: do so before quoting results). Left out, as doubtful in those transcriptions: the doubtful primary c_x, c_y dampers and the secondary "bending" stiffness
# K2b of unclear meaning; the anti-roll bar is taken per bogie.
# Contact: the benchmark vehicle ran P8 wheels on BS113A rails, which are not available here;
# this model uses the Manchester CONTACT benchmark's S1002 wheel and UIC60 rail inclined 1:40
# (models/profiles/MBench_*; Shackleton & Iwnicki, via eve70a/CONTACT), r0 = 0.46 m. Kalker's
# linear law with Johnson-Vermeulen saturation at mu = 0.4.
# Running: 160 km/h over a synthetic German-low track filtered to 3-70 m, 500 m: a generic
# run, not one of the benchmark's published cases.
# Nothing in the engine is specific to this vehicle or to the Corail: only this file differs.
# Frames and signs: NOTATION.md.
name: manchester_vehicle1
description: >
  Manchester Benchmark Vehicle 1 (Iwnicki 1998), 27 DOF, S1002 on UIC60 1:40 with saturated
  Kalker creep, 160 km/h on a synthetic German-low track (3-70 m, 500 m).

parameters:
  V: 160 / 3.6             # m/s, a generic running speed for a passenger coach

  # ---- wheelsets (MBV1, Iwnicki 1998 Table 1 -- docs/sources.md [Iwnicki 1998])
  m_w: 1813                # kg
  Iwx: 1120                # kg m^2
  Iwy: 112                 # kg m^2
  Iwz: 1120                # kg m^2
  r0: 0.46                 # m, wheel radius

  # ---- bogie frame (MBV1)
  m_f: 2615                # kg
  Ifx: 1722                # kg m^2
  Ify: 1476                # kg m^2
  Ifz: 3067                # kg m^2
  h_f: 0.60                # m, frame CoG above rail

  # ---- car body (MBV1)
  m_c: 32000               # kg
  Icx: 56800               # kg m^2
  Icy: 1.97e6              # kg m^2
  Icz: 1.97e6              # kg m^2
  h_c: 1.80                # m, car-body CoG above rail

  # ---- geometry (MBV1)
  a: 9.5                   # m, bogie-centre semi-spacing
  c: 1.28                  # m, half wheelbase
  b1: 1.0                  # m, primary lateral semi-spacing
  b2: 1.0                  # m, secondary lateral semi-spacing
  h2: 0.8275               # m, secondary suspension height above rail
  h_stop: 0.65             # m, lateral bump-stop height above rail
  h_floor: 1.20            # m, floor height for the comfort points: an assumption

  # ---- primary suspension, per axlebox (MBV1)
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
  k_arb: 940e3             # N m/rad, anti-roll bar, taken per bogie (not stated in the source)
  stop_play: 0.025         # m, lateral bump-stop free play

  # ---- track and contact (Manchester contact benchmark set-up)
  gauge: 1.435             # m
  flange_back: 1.360       # m
  friction: 0.4            # wheel-rail friction, dry rail (docs/sources.md [Johnson 1985])

speed: V

templates:
  # A Y 32 bogie: frame and two wheelsets, primary suspension per axlebox, wheel-rail contact
  # per wheelset, secondary suspension, anti-roll bar and lateral bump stop to the car body.
  # `x` is the bogie centre's longitudinal position.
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
      # wheel-rail contact: S1002 on UIC60, the rail files already inclined 1:40; saturated
      # Kalker creep; wheelset vertical following the track
      - {name: contact1, type: wheel_rail, wheelset: ws1, wheel: profiles/MBench_S1002_v3.prw,
         rail: profiles/MBench_UIC60_v3.prr, inclination: none, gauge: gauge, flange_back: flange_back, radius: r0,
         creep: johnson_vermeulen, friction: friction, normal: track}
      - {name: contact2, type: wheel_rail, wheelset: ws2, wheel: profiles/MBench_S1002_v3.prw,
         rail: profiles/MBench_UIC60_v3.prr, inclination: none, gauge: gauge, flange_back: flange_back, radius: r0,
         creep: johnson_vermeulen, friction: friction, normal: track}

bodies:
  - name: carbody
    mass: m_c
    inertia: [Icx, Icy, Icz]
    position: [0, 0, h_c]
    free: [y, z, roll, pitch, yaw]

instances:
  - {name: front, template: bogie, parameters: {x: a}}
  - {name: rear, template: bogie, parameters: {x: -a}}

outputs:
  - {name: ws_ay, body: front.ws1, quantity: acceleration, direction: y, at: [0, b1, 0]}
  - {name: bogie_ay, body: front.frame, quantity: acceleration, direction: y}
  - {name: bogie_az, body: front.frame, quantity: acceleration, direction: z}
  - {name: floor_centre_ay, body: carbody, quantity: acceleration, direction: y, at: [0, 0, h_floor - h_c]}
  - {name: floor_centre_az, body: carbody, quantity: acceleration, direction: z, at: [0, 0, h_floor - h_c]}
  - {body: front.ws1, quantity: displacement, direction: y}
  - {element: front.contact1, channel: y_rel}
  - {element: front.contact1, channel: left.Y}
  - {element: front.contact1, channel: left.N}
  - {element: front.contact1, channel: right.Y}
  - {element: front.contact1, channel: right.N}

track:
  spectrum: german-low
  seed: 2
  length: 500 + 2 * (a + c) + 1   # m
  dx: 0.25                 # m
  band: [3, 70]            # m
  start: a + c + 0.5       # m

simulation:
  duration: 500 / V        # s
  output_rate: 200
  integrator: bdf
  rtol: 1e-5
  atol: 1e-6

analysis:
  channels: [ws_ay, bogie_ay, bogie_az, floor_centre_ay, floor_centre_az]
  lowpass_hz: 10
  peak_min_hz: 0.5
  time_plots:
    - {title: "Leading wheelset lateral displacement relative to the track", file: ws_y_rel, channels: [front.contact1.y_rel]}
  comfort:
    - {name: floor centre, y: floor_centre_ay, z: floor_centre_az}
  safety:
    axles:
      - {name: front.ws1, y_left: front.contact1.left.Y, q_left: front.contact1.left.N, y_right: front.contact1.right.Y, q_right: front.contact1.right.N}
