# The single wheelset of Touati et al. 2018 without creep forces on a perfect tangent track
# (Touati, Lamdouar & Bouyahyaoui 2018, IJMET 9(7), section 2): S1002 wheels on 54E1 rails
# inclined 1:20, gauge 1435 mm, released from a 5 mm lateral displacement. The wheelset's
# vertical follows the track; lateral, roll and yaw are its degrees of freedom (the paper's
# configuration). The run with Kalker's linear creep (figure 20) is
# models/examples/wheelset.yaml.
# Frames and signs: NOTATION.md.
name: single_wheelset_no_creep
description: >
  The wheelset of Touati et al. 2018 (Table 1) on S1002/54E1 1:20 without creep forces, 5 mm
  initial lateral displacement, no suspension.

parameters:
  V: 160 / 3.6      # m/s, Touati et al. 2018, Table 1 (160 km/h)
  r0: 0.445         # m, nominal rolling radius, Touati et al. 2018, Table 1
  m_w: 2000         # kg, wheelset mass, Touati et al. 2018, Table 1
  Iwx: 980          # kg m^2, roll inertia, Touati et al. 2018, Table 1
  Iwy: 84           # kg m^2, spin inertia, Touati et al. 2018, Table 1
  Iwz: 980          # kg m^2, yaw inertia, Touati et al. 2018, Table 1
  # The paper's e = 1.5 m is the full distance between the contact points (Touati 2018 Table 1,
  # docs/sources.md; at 1435 mm gauge it cannot be the half distance); here the contact points follow from the profiles: 1360 mm flange backs place the
  # taping lines 1500 mm apart (EN 13715).
  flange_back: 1.360  # m, EN 13715 / Touati et al. 2018
  gauge: 1.435        # m, Touati et al. 2018 (nominal gauge)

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
  - name: contact
    type: wheel_rail
    wheelset: ws
    wheel: S1002          # EN 13715, built in
    rail: 54E1            # EN 13674-1, built in
    inclination: "1:20"   # the paper's rail cant (2.86 deg)
    gauge: gauge
    flange_back: flange_back
    radius: r0
    creep: none            # the paper's "null creep forces" case (figure 19)
    friction: 0.4         # only for the Nadal limit with Kalker's linear law (dry rail; docs/sources.md [Nadal 1908])
    normal: track         # vertical follows the track, loads from the vertical equilibrium

outputs:
  - {body: ws, quantity: displacement, direction: y}
  - {body: ws, quantity: displacement, direction: roll}
  - {body: ws, quantity: displacement, direction: yaw}
  - {element: contact, channel: left.N}
  - {element: contact, channel: right.N}
  - {element: contact, channel: left.Y}
  - {element: contact, channel: right.Y}
  - {element: contact, channel: left.YQ}
  - {element: contact, channel: right.YQ}
  - {element: contact, channel: sum_Y}

# 5 mm lateral displacement (Touati et al. 2018, §2), yaw held at zero; the roll settles on the contact
# geometry.
initial:
  ws.y: 0.005
  ws.yaw: 0

simulation:
  duration: 3
  output_rate: 500
  integrator: bdf
  rtol: 1e-6
  atol: 1e-9

# Plots like the paper's figures 19-20 (engine run writes them with report.md).
analysis:
  channels: [ws.y]
  lowpass_hz: null         # a free transient: no filtering before the PSD
  psd: {segment_s: 100, detrend: mean}   # one segment over the whole (short) run
  peak_min_hz: 0.1
  peak_count: 1
  time_plots:
    - {title: "Wheelset lateral displacement (Touati et al. 2018, figures 19-20)", file: lateral, channels: [ws.y]}
    - {title: "Wheelset roll", file: roll, channels: [ws.roll]}
    - {title: "Wheelset yaw", file: yaw, channels: [ws.yaw]}
    - {title: "Wheel loads", file: loads, channels: [contact.left.N, contact.right.N]}
    - {title: "Derailment quotient Y/Q", file: yq, channels: [contact.left.YQ, contact.right.YQ]}
