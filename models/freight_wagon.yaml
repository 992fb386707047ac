# A two-axle freight wagon with UIC double-link suspension: 20 t, 9 m wheelbase, S1002 wheels
# on 60E1 rails inclined 1:40, running at 100 km/h over a synthetic track: 11 degrees of
# freedom (car body in lateral, vertical, roll, pitch and yaw; both wheelsets in lateral,
# roll and yaw, following the track vertically) and 12 friction states.
#
# The suspension is the one of European two-axle wagons (UIC double-link; its dynamics:
# M. Hoffmann, Dynamics of European two-axle freight wagons, PhD thesis, Technical University
# of Denmark, 2006 -- docs/sources.md [Hoffmann 2006]): at each axlebox a leaf spring carries
# the load, hung from the underframe by links that swing laterally and longitudinally, and
# dry friction -- between the leaves, and in the links -- is the only damping. Here, per
# axlebox:
# - `leaf`: the leaf spring as a tabulated two-stage force-deflection curve (softer up to
#   d1, stiffer beyond, as the springs of wagons built for two load states);
# - `links`: the swinging links as lateral and longitudinal springs;
# - `friction_x`, `friction_y`, `friction_z`: Dahl friction elements whose slip force is
#   a friction coefficient times the spring's load, N = W + k2 * (compression beyond the
#   static one), so the damping grows with the payload as in the real suspension.
#
# Parameter values are assumptions of the right order for such a wagon, chosen here and
# documented one by one below; they are not the data of a particular wagon (no such data set
# is public), and no value is tuned to a result. The 20 t, the 9 m wheelbase, S1002/60E1 1:40
# and 100 km/h are the specification of the example.
#
# A linear analysis (engine stability, the report's modes) sees every friction element
# stuck: a spring of its stick stiffness; the engine warns and says below which amplitude
# that holds. The time simulation slides.
# Frames and signs: NOTATION.md (x forward, y left, z up; SI units).
name: freight_wagon
description: >
  Two-axle freight wagon (20 t, 9 m wheelbase) with UIC double-link suspension: two-stage
  leaf springs and load-proportional dry friction at each axlebox; S1002 wheels on 60E1 rails
  1:40, saturated creep (Shen-Hedrick-Elkins, mu 0.36); 100 km/h on a synthetic German
  high-disturbance track (600 m analysed after a 50 m run-in).

parameters:
  V: 100 / 3.6              # m/s, the example's running speed
  g0: 9.80665               # m/s^2, standard gravity (the engine's default)
  # ---- masses (assumed; the 20 t total is the specification)
  m_w: 1300                 # kg, wheelset with 920 mm wheels (assumed, typical freight axle)
  m_c: 20000 - 2 * m_w      # kg, car body with its load: 20 t in all
  Iwx: 700                  # kg m^2, wheelset roll and yaw (assumed: two wheels of ~400 kg
  Iwz: 700                  #   at 0.75 m, plus the axle)
  Iwy: 100                  # kg m^2, wheelset spin (two 920 mm wheels, radius of gyration ~0.3 m)
  # car body as a uniform box of 14 m x 2.8 m x 2.0 m (assumed loaded envelope)
  Icx: m_c * (2.8^2 + 2.0^2) / 12      # kg m^2
  Icy: m_c * (14.0^2 + 2.0^2) / 12     # kg m^2
  Icz: m_c * (14.0^2 + 2.8^2) / 12     # kg m^2
  h_c: 1.50                 # m, centre of gravity above rail (assumed, loaded)
  # ---- geometry
  a: 9.0 / 2                # m, half wheelbase (specification: 9 m)
  r0: 0.46                  # m, nominal rolling radius (920 mm wheels)
  b1: 1.0                   # m, lateral semi-spacing of the leaf springs (assumed)
  h_s: 0.75                 # m, height of the spring hangers above rail (assumed)
  # ---- leaf springs, per axlebox (assumed: two stages, ~55 mm static deflection loaded)
  W: m_c * g0 / 4           # N, static load per spring
  k1: 0.6e6                 # N/m, first stage
  k2: 1.2e6                 # N/m, second stage
  d1: 0.040                 # m, compression where the second stage starts
  d_s: d1 + (W - k1 * d1) / k2   # m, static compression (the nominal position carries W)
  # ---- links, per axlebox (assumed: pendulum stiffness of the order W / L for links of
  #      0.15-0.3 m; longitudinally stiffer)
  k_x: 0.6e6                # N/m
  k_y: 0.3e6                # N/m
  # ---- dry friction, per axlebox (assumed coefficients on the spring load)
  mu_z: 0.10                # between the leaves
  mu_x: 0.15                # links, longitudinal
  mu_y: 0.15                # links, lateral
  k_s: 5e7                  # N/m, stick stiffness: slip displacements 0.1-0.15 mm
  # ---- track and contact (EN 13715 wheelset, 1360 mm flange backs)
  gauge: 1.435              # m
  flange_back: 1.360        # m
  friction: 0.36            # wheel-rail friction (dry rail, the EN 14363 Nadal limit's value)
  run_in: 50                # m, irregularities faded in ahead of the leading wheelset
  section: 600              # m, analysed length
  track_seed: 1

speed: V

templates:
  # One axle: the wheelset, its two axleboxes' suspension to the car body and its contact.
  # `x` is the axle's longitudinal position.
  axle:
    parameters:
      x: 0
    bodies:
      - name: ws
        mass: m_w
        inertia: [Iwx, Iwy, Iwz]
        position: [x, 0, r0]
        free: [y, roll, yaw]
        prescribed: {z: track}
        spin: rolling
    elements:
      # leaf springs: force against compression beyond the static one [m], tension-positive
      # (the spring pushes the axlebox down and the underframe up)
      - {name: leaf_l, type: tabulated, direction: z,
         from: {body: carbody, at: [x, b1, h_s - h_c]}, to: {body: ws, at: [0, b1, 0]},
         force_deflection: [[-d_s, 0], [d1 - d_s, k1 * d1], [0.1, k1 * d1 + k2 * (0.1 + d_s - d1)]]}
      - {name: leaf_r, type: tabulated, direction: z,
         from: {body: carbody, at: [x, -b1, h_s - h_c]}, to: {body: ws, at: [0, -b1, 0]},
         force_deflection: [[-d_s, 0], [d1 - d_s, k1 * d1], [0.1, k1 * d1 + k2 * (0.1 + d_s - d1)]]}
      - {name: links_l, type: spring_damper,
         from: {body: carbody, at: [x, b1, h_s - h_c]}, to: {body: ws, at: [0, b1, 0]},
         stiffness: [k_x, k_y, 0]}
      - {name: links_r, type: spring_damper,
         from: {body: carbody, at: [x, -b1, h_s - h_c]}, to: {body: ws, at: [0, -b1, 0]},
         stiffness: [k_x, k_y, 0]}
      # dry friction on the spring load N = W + k2 * (compression beyond the static one)
      - {name: friction_zl, type: friction, direction: z, friction: mu_z,
         from: {body: carbody, at: [x, b1, h_s - h_c]}, to: {body: ws, at: [0, b1, 0]},
         normal_preload: W, normal_stiffness: k2, stick_stiffness: k_s}
      - {name: friction_zr, type: friction, direction: z, friction: mu_z,
         from: {body: carbody, at: [x, -b1, h_s - h_c]}, to: {body: ws, at: [0, -b1, 0]},
         normal_preload: W, normal_stiffness: k2, stick_stiffness: k_s}
      - {name: friction_yl, type: friction, direction: y, friction: mu_y,
         from: {body: carbody, at: [x, b1, h_s - h_c]}, to: {body: ws, at: [0, b1, 0]},
         normal_direction: z, normal_preload: W, normal_stiffness: k2, stick_stiffness: k_s}
      - {name: friction_yr, type: friction, direction: y, friction: mu_y,
         from: {body: carbody, at: [x, -b1, h_s - h_c]}, to: {body: ws, at: [0, -b1, 0]},
         normal_direction: z, normal_preload: W, normal_stiffness: k2, stick_stiffness: k_s}
      - {name: friction_xl, type: friction, direction: x, friction: mu_x,
         from: {body: carbody, at: [x, b1, h_s - h_c]}, to: {body: ws, at: [0, b1, 0]},
         normal_direction: z, normal_preload: W, normal_stiffness: k2, stick_stiffness: k_s}
      - {name: friction_xr, type: friction, direction: x, friction: mu_x,
         from: {body: carbody, at: [x, -b1, h_s - h_c]}, to: {body: ws, at: [0, -b1, 0]},
         normal_direction: z, normal_preload: W, normal_stiffness: k2, stick_stiffness: k_s}
      - {name: contact, type: wheel_rail, wheelset: ws, wheel: S1002, rail: 60E1,
         inclination: "1:40", gauge: gauge, flange_back: flange_back, radius: r0,
         creep: shen_hedrick_elkins, friction: friction, normal: track}

bodies:
  - name: carbody
    mass: m_c
    inertia: [Icx, Icy, Icz]
    position: [0, 0, h_c]
    free: [y, z, roll, pitch, yaw]

instances:
  - {name: front, template: axle, parameters: {x: a}}
  - {name: rear, template: axle, parameters: {x: -a}}

outputs:
  - {name: floor_front_ay, body: carbody, quantity: acceleration, direction: y, at: [a, 0, 1.2 - h_c]}
  - {name: floor_front_az, body: carbody, quantity: acceleration, direction: z, at: [a, 0, 1.2 - h_c]}
  - {name: floor_centre_ay, body: carbody, quantity: acceleration, direction: y, at: [0, 0, 1.2 - h_c]}
  - {name: floor_centre_az, body: carbody, quantity: acceleration, direction: z, at: [0, 0, 1.2 - h_c]}
  - {name: floor_rear_ay, body: carbody, quantity: acceleration, direction: y, at: [-a, 0, 1.2 - h_c]}
  - {name: floor_rear_az, body: carbody, quantity: acceleration, direction: z, at: [-a, 0, 1.2 - h_c]}
  - {body: front.ws, quantity: displacement, direction: y}
  - {body: carbody, quantity: displacement, direction: y}
  - {element: front.contact, channel: y_rel}
  - {element: rear.contact, channel: y_rel}
  - {element: front.friction_zl, quantity: force, direction: z}
  - {element: front.friction_yl, quantity: force, direction: y}
  - {element: front.friction_xl, quantity: force, direction: x}
  - {element: front.friction_zl, channel: slip_force}
  - {element: front.contact, channel: left.Y}
  - {element: front.contact, channel: left.N}
  - {element: front.contact, channel: right.Y}
  - {element: front.contact, channel: right.N}
  - {element: rear.contact, channel: left.Y}
  - {element: rear.contact, channel: left.N}
  - {element: rear.contact, channel: right.Y}
  - {element: rear.contact, channel: right.N}

track:
  spectrum: german-high     # ORE B176 / DB high-disturbance spectrum: a secondary freight line
  seed: track_seed
  length: run_in + section + 2 * a + 20 + 1
  dx: 0.25                  # m, EN 13848-1 sampling step
  band: [3, 70]             # m, EN 13848-1 wavelength band D1
  start: a + 0.5            # m: the rear wheelset starts on the record
  run_in: run_in

simulation:
  duration: (run_in + 2 * a + section) / V
  output_rate: 200
  integrator: bdf           # the stick phases of the friction are stiff
  # The wheelsets run into their flange roots (y_rel up to ±5.5 mm of the 6.2 mm flange
  # clearance) in stick-slip motion: the maxima of Y/Q and ΣY then change by 5-20 % when the
  # tolerances are cut tenfold, at
  # rtol 1e-5 as at 1e-6 (`engine run --check-accuracy`): they are not converged, and a
  # safety assessment would need many track seeds. The spectra's peaks, W_z and N_MV move
  # by under 1 % (one lateral PSD's strongest peak switches between two peaks of similar
  # height), the floor accelerations' RMS by up to 3.4 %.
  rtol: 1e-6
  atol: 1e-7

analysis:
  channels: [floor_front_ay, floor_front_az, floor_centre_ay, floor_centre_az]
  lowpass_hz: 20
  peak_min_hz: 0.5
  psd: {segment_s: 10, overlap: 0.5, window: hann, detrend: linear}
  plots:
    - {title: "Car-body lateral acceleration above the front axle", file: floor_lateral, channels: [floor_front_ay, floor_centre_ay]}
    - {title: "Car-body vertical acceleration above the front axle", file: floor_vertical, channels: [floor_front_az, floor_centre_az]}
  time_plots:
    - {title: "Wheelset lateral displacement relative to the track", file: ws_y_rel, channels: [front.contact.y_rel, rear.contact.y_rel]}
    - {title: "Front left axlebox friction forces", file: friction, channels: [front.friction_zl.force.z, front.friction_yl.force.y, front.friction_xl.force.x, front.friction_zl.slip_force]}
    - {title: "Front wheelset wheel loads", file: ws_loads, channels: [front.contact.left.N, front.contact.right.N]}
  comfort:
    - {name: floor front, y: floor_front_ay, z: floor_front_az}
    - {name: floor centre, y: floor_centre_ay, z: floor_centre_az}
  safety:
    axles:
      - {name: front.ws, y_left: front.contact.left.Y, q_left: front.contact.left.N, y_right: front.contact.right.Y, q_right: front.contact.right.N}
      - {name: rear.ws, y_left: rear.contact.left.Y, q_left: rear.contact.left.N, y_right: rear.contact.right.Y, q_right: rear.contact.right.N}
  report_notes:
    - "Suspension and mass data are assumptions of the right order for a loaded two-axle
      wagon with UIC double-link suspension (models/freight_wagon.yaml documents each one);
      they are not the data of a particular wagon."
    - "The friction elements are linearised stuck in the modes table: the modes hold for
      motions below the slip displacements (0.1-0.15 mm); in the time simulation the
      friction slides."
    - "The track is synthetic (German high-disturbance spectrum, seed 1, 3-70 m)."
    - "The wheelsets run into their flange roots (lateral displacement relative to the track
      up to about ±5.5 mm, of a 6.2 mm flange clearance) in stick-slip motion of the
      suspension: the maxima of Y/Q and ΣY are
      not converged in the integration tolerances (they change by 5-20 % at a tenth of
      them; engine run --check-accuracy), unlike the spectra and comfort figures."
