# A small robotic telescope (issue 27): a 1-m telescope of the Las Cumbres Observatory network at Cerro
# Tololo with its Sinistro camera, running a g/r/i monitoring survey of the Small Magellanic Cloud (114
# fields of 0.195 deg2 within 2.5 deg of its centre). Every number says where it comes from; "assumed" marks
# an engineering estimate where no published figure was at hand.
#   build/fbsched --config config/lco1m.yaml simulate --nights 60 --out lco.db
# Sources: the Sinistro instrument page (lco.global/observatory/instruments/sinistro: 4k x 4k 15 um pixels,
# 26.5 x 26.5 arcmin, 0.389 arcsec pixels, 7.5-8 e- read noise, 0.002 e-/pixel/s dark at -100 C, 28 s cycle
# (readout and overheads), SDSS u' g' r' i' z_s and Bessell filters); Brown et al. 2013, PASP 125:1031 (the
# LCO network: 1-m telescopes on equatorial C-ring mounts).
site:
  # Cerro Tololo Inter-American Observatory, LCO's node (CTIO: 30.1675 S, 70.8047 W, 2,198 m).
  name: LCO-1m-CTIO
  latitude_deg: -30.1675
  longitude_deg: -70.8047
  height_m: 2198.0
sky_grid:
  # Fields of the camera's size, 0.02 deg overlaps (tools/field_grid.py --width 0.4417 --height 0.4417
  # --overlap 0.02 --dec-min -76 --dec-max -69 --disc 13.1867 -72.8286 2.5).
  type: fields
  fields_csv: lco1m_smc_fields.csv
camera:
  # 26.5 x 26.5 arcmin (Sinistro page), every pixel active.
  shape: rectangle
  width_deg: 0.4417
  height_deg: 0.4417
  fill_factor: 1.0
  pixel_scale_arcsec: 0.389
  read_noise_e: 8.0
  dark_e_per_s: 0.002
  # A 1.0 m primary (Brown et al. 2013) with its secondary and baffles shadowing a fifth of it (assumed).
  aperture_m: 1.0
  obstructed_fraction: 0.2
bands:
  # SDSS g' r' i'. Throughput: atmosphere at zenith (the LSST's k_atm, the same sky 10 km from Cerro Pachon:
  # g 0.82, r 0.89, i 0.92) x two aluminium mirrors (0.77) x corrector and window (0.95) x filter (0.90) x
  # CCD QE (back-illuminated: 0.80 g, 0.90 r, 0.75 i; assumed) = g 0.43, r 0.53, i 0.45 over SDSS's
  # passbands (approx.). Dark sky: Cerro Pachon's (the LSST defaults). One 120 s exposure a visit (assumed,
  # the survey's design: ~22 mag in r).
  g: {throughput: 0.43, band_nm: [400.0, 550.0], exposure_s: 120.0, nexp: 1}
  r: {throughput: 0.53, band_nm: [560.0, 690.0], exposure_s: 120.0, nexp: 1}
  i: {throughput: 0.45, band_nm: [690.0, 820.0], exposure_s: 120.0, nexp: 1}
observatory:
  # Equatorial C-ring mount (Brown et al. 2013): no rotator. Slews of a few deg/s (assumed).
  mount: equatorial
  altitude_axis: {speed_deg_s: 5.0, accel_deg_s2: 2.0, jerk_deg_s3: 8.0}
  azimuth_axis: {speed_deg_s: 5.0, accel_deg_s2: 2.0, jerk_deg_s3: 8.0}
  altitude_min_deg: 25.0
  altitude_max_deg: 88.0
  settle_s: 2.0
  dome_azimuth: {speed_deg_s: 4.0, accel_deg_s2: 2.0}
  # The 28 s cycle (readout and overheads) between exposures, overlapping the slew; filter wheels turn in
  # seconds (assumed 15 s).
  readout_s: 28.0
  shutter_s: 0.5
  filter_change_s: 15.0
  closed_loop_s: 0.0
  filter_slots: 3
  bright_moon_filters: [g, r, i]
  dark_moon_filters: [g, r, i]
seeing:
  # Cerro Tololo's seeing is Cerro Pachon's (the defaults); the 1-m delivers ~1.5-2 arcsec: a system term of
  # 1.2 arcsec at zenith added in quadrature (assumed), no LSST-specific scalings.
  fwhm_sys_zenith_arcsec: 1.2
  eff_scale: 1.0
  atm_scale: 1.0
footprint:
  # The SMC: every field, g r i alike.
  regions:
    - {name: SMC, dec_min_deg: -90.0, dec_max_deg: -60.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.0, 1.0, 1.0, 1.0, 0.0, 0.0]}
  dd_fields: []
scheduler:
  # Each field once a night in each band at most; no pairs (a monitoring cadence of nights).
  regions:
    - {region: SMC, nightly_cap: 3, pairs: false, no_uy: false, no_uy_second_visit: false}
  airmass_max: 2.0
  dither: false
  dither_radius_deg: 0.1
deep_drilling:
  enabled: false
train:
  # `build/fbsched --config config/lco1m.yaml train de --out theta_lco.yaml --threads 2` (1 min 22 s): 6.216
  # on its episodes with (1, 9.45, 0.163, 0.614, 6.58, 14.4), but 5.923 held out (14 nights from 2026-03-01,
  # when the SMC is low), below the LSST's theta (6.122) and theta0 (5.949): it did not generalise, so the
  # scheduler keeps the LSST's theta. No pair term (the survey takes none).
  objective: "footprint_balance:3,open_shutter_fraction:4"
  episodes: {start: "", nights: 28, hours: 0.0, seeds: [1, 2, 3]}
  holdout: {start: "2026-03-01", nights: 14, seeds: [101]}
  de: {population: 16, generations: 12, seed: 1, upper: 30.0, start_from_configured: true}
