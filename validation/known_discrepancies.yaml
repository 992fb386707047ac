# Known discrepancies: checks of `engine validate` that fail their literature reference for a
# reason that has been investigated and documented, and that are not tuned away.
#
# Each entry names one check exactly (the case id and the check's quantity as the table prints
# them), why it fails, what shows it, and when it was reviewed. A listed check is reported as
# KNOWN and does not make `engine validate` or `cargo test` fail; if it starts passing it is
# reported as FIXED and fails, so whoever fixes it removes the entry here. A check outside its
# tolerance that is not listed fails. Review this list whenever an entry is added.

- case: en15302.annex_d.E3
  check: tan γe at ŷ = 2.5 mm
  reason: >-
    The tread-to-flange-root contact jump of E3 lies within microns of a grid node of the
    Annex E Δr table, closer than the Annex D profile data can place it.
  evidence: >-
    The contact jumps at y = 2.49588 mm, 4.1 µm before the 0.1 mm node where the Annex E Δr has
    not jumped yet (a gap of 0.72 µm decides it); the Annex D profiles are splines through a
    1 mm table given to 0.001 mm, which fixes the jump only to ±11.4 µm; with the rails 5 µm
    further out every amplitude passes (validation/contact_geometry.md §2).
  date: 2026-12-22

- case: en15302.annex_d.E3
  check: tan γe at ŷ = 2.6 mm
  reason: >-
    The same tread-to-flange-root jump as at ŷ = 2.5 mm: the amplitudes just above it integrate
    over the jump, which the Annex D data place only to ±11.4 µm.
  evidence: >-
    As for ŷ = 2.5 mm (validation/contact_geometry.md §2); 0.1445 against the limits
    [0.037, 0.112].
  date: 2026-12-22

- case: en15302.annex_d.E3
  check: tan γe at ŷ = 2.7 mm
  reason: >-
    The same tread-to-flange-root jump as at ŷ = 2.5 mm, which the Annex D data place only to
    ±11.4 µm.
  evidence: >-
    As for ŷ = 2.5 mm (validation/contact_geometry.md §2); 0.1931 against the limits
    [0.088, 0.188].
  date: 2026-12-22

- case: en15302.annex_d.E3
  check: tan γe at ŷ = 6.7 mm
  reason: >-
    The flange-root-to-flange jump of E3 lies 1.0 µm before the 6.7 mm node, closer than the
    Annex D profile data can place it.
  evidence: >-
    The jump is at y = 6.69898 mm (a gap of 1.05 µm); PCHIP between the same 1 mm table points
    puts it at 6.7057 mm, where the check passes (validation/contact_geometry.md §2).
  date: 2026-12-22

- case: touati2018.corail.psd_peaks
  check: wheelset lateral PSD peak vs measurement (Touati et al. 2018)
  reason: >-
    The Y 32 bogie's suspension and frame data are not public; the model uses the Manchester
    Benchmark Vehicle 1 substitutes (Iwnicki 1998) on a synthetic German-low track, not the
    paper's measured track, and the paper does not give the speed of its simulated PSDs.
  evidence: >-
    3.18 Hz (with 3.02 and 2.50 Hz close behind) against the measured 4.93 Hz and the paper's
    model 4.38 Hz; over track seeds 1-6 (`engine run models/corail.yaml --set track_seed=N`) the
    strongest peak lies at 2.67-3.31 Hz on five seeds and at 4.16 Hz (-15.6 %, just outside)
    on seed 2, so the peak is set by the track realisation as much as by the vehicle; the
    car-body bounce, which depends on the documented car-body data, agrees within 9 % on every
    one of those seeds (1.15-1.30 Hz against 1.26 Hz; docs/models.md, Corail).
  date: 2026-12-22

- case: touati2018.corail.psd_peaks
  check: bogie lateral PSD peak vs measurement (Touati et al. 2018)
  reason: >-
    The substitute (Manchester Benchmark Vehicle 1) primary and secondary suspension, as for the
    wheelset lateral peak.
  evidence: >-
    3.20 Hz against the measured 4.67 Hz and the paper's model 4.30 Hz; over track seeds 1-6
    the strongest peak lies at 2.69-4.11 Hz (seed 4 would pass, -12.0 %), a spread that shows
    the peak of a 55 s record is set by the track realisation as much as by the vehicle
    (docs/models.md, Corail).
  date: 2026-12-22

- case: touati2018.corail.psd_peaks
  check: bogie vertical PSD peak vs measurement (Touati et al. 2018)
  reason: >-
    With the substitute suspension the bogie bounce mode lies near 7.4 Hz, so the paper's
    4.30 Hz "bogie vertical" peak cannot be that mode in this model.
  evidence: >-
    8.42 Hz against the measured 4.78 Hz (7.92-8.60 Hz over track seeds 1-6); the eigenvalue
    analysis gives the bogie bounce at 7.4 Hz and a hand estimate 7.46 Hz (docs/models.md,
    Corail).
  date: 2026-12-22
