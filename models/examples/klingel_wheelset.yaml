# Klingel's kinematic oscillation: a coned wheelset with very large creep coefficients and no
# suspension (Klingel 1883, Organ Fortschr. Eisenbahnwes. 38; textbook form in Wickens,
# "Fundamentals of Rail Vehicle Dynamics", Swets & Zeitlinger 2003, §2; docs/sources.md
# [Klingel 1883], [Wickens 2003]). With creep coefficients → ∞ the creepages vanish and the wheelset rolls on
# the kinematic wavelength L = 2π √(r0 b / λe), b = half the contact-point distance, λe the
# effective conicity of the wheelset on its rails. The linearised modes (engine stability) and
# the validation case stability.klingel compare the engine with it.
#
# Geometry: pure cones of conicity λ = 0.05 on 54E1 rails inclined 1:20. atan(0.05) equals the
# inclination atan(1/20), so the centred cones touch the rail-head crown at its apex. The roll
# of the wheelset on the rails changes the contact angles and makes λe slightly different from
# λ; the validation case takes λe from the contact table and reports both.
# Frames and signs: NOTATION.md.
name: klingel_wheelset
description: >
  Coned wheelset (λ = 0.05) on 54E1 1:20, Kalker linear creep with every creep coefficient
  multiplied by 1000, no suspension; released from a 2 mm lateral displacement.

parameters:
  V: 20             # m/s (72 km/h): Klingel's wavelength does not depend on the speed (see below)
  r0: 0.445         # m, nominal rolling radius, Touati et al. 2018, Table 1
  m_w: 2000         # kg, wheelset mass, Touati et al. 2018, Table 1
  Iwx: 980          # kg m^2, roll inertia, Touati et al. 2018, Table 1
  Iwy: 84           # kg m^2, spin inertia, Touati et al. 2018, Table 1
  Iwz: 980          # kg m^2, yaw inertia, Touati et al. 2018, Table 1
  flange_back: 1.360  # m, EN 13715 (taping lines 1500 mm apart)
  gauge: 1.435        # m, nominal gauge (EN 13848-1)
  # Factor on Kalker's creep coefficients: Klingel's motion is the limit of infinite creep
  # coefficients; with ×1000 (f ≈ 1e10 N) the inertia terms, relative m V ω / f ≈ 1e-5, are
  # negligible. The wheelset rolls at the rolling radius of its contact (the default spin;
  # on the rail crown 0.44492 m, not r0): with the nominal V/r0 instead, the static
  # longitudinal creep forces that spin leaves, changed by the load the lateral inertia and
  # gyroscopic moment move between the wheels, lengthen the wavelength with speed (λ = 0.05:
  # 16.25 m at 40 m/s against 16.10 m) — see stability.klingel.modes.
  creep_scale: 1000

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
    wheel: cone(0.05)     # pure cone λ = 0.05, ±60 mm about the taping line (no flange)
    rail: 54E1            # EN 13674-1, built in
    inclination: "1:20"
    gauge: gauge
    flange_back: flange_back
    radius: r0
    creep: kalker_linear
    creep_scale: creep_scale
    normal: track         # vertical follows the track, loads from the vertical equilibrium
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
