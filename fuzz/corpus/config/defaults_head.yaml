# fbsched default configuration: every model parameter, with its source.
# A config file given with --config may override any subset of these keys; an unknown key or a value of the
# wrong type is an error. References are to ../shared/REFERENCE.md sections and the sources named there.

site:
  # Rubin Observatory, Cerro Pachon (rubin_scheduler utils/site.py). Longitude east positive.
  name: LSST
  latitude_deg: -30.244628
  longitude_deg: -70.74941
  height_m: 2650.0
  # No site weather: altitudes are geometric (no refraction is modelled), so temperature, pressure and
  # humidity would be used by nothing.

time:
  # UT1 - UTC in seconds. No IERS table ships with fbsched, so UT1 = UTC + dut1 with dut1 = 0 by default
  # (|dut1| < 0.9 s by definition of UTC: at most 0.004 deg of hour angle).
  dut1_s: 0.0

survey:
  # Default survey start 2025-11-01T12:00 UTC = MJD 60980.5 (rubin_scheduler utils/constants.py).
  start: "2025-11-01T12:00:00"
  # A night runs from the Sun at -12 deg in the evening to -12 deg in the morning (rubin ModelObservatory).
  night_sun_alt_deg: -12.0
  # Astronomical twilight: the almanac's twilight times (`fbsched ephem`); the survey's night is
  # night_sun_alt_deg above.
  twilight_sun_alt_deg: -18.0
  # Sunrise/sunset and moonrise/moonset: the centre of the disc 50 arcmin below the geometric horizon
  # (34' standard refraction + 16' semi-diameter), the almanac convention (Meeus 1998, ch. 15).
  rise_set_alt_deg: -0.8333

sky_grid:
  # healpix: a HEALPix RING grid of the given nside (16, 32, 64 or 128); fields: a CSV of id,ra_deg,dec_deg.
  type: healpix
  nside: 32
  fields_csv: ""
  # LSST field of view 3.5 deg diameter (9.6 deg^2): radius 1.75 deg (REFERENCE.md section 3).
  fov_radius_deg: 1.75

bands:
  # Per band: flat-SED m5 coefficients Cm, dCm_inf, k_atm, zenith dark sky m_dark (mag/arcsec^2) and effective
  # wavelength (rubin_scheduler utils/m5_flat_sed.py, sys_eng_vals.py; REFERENCE.md section 4); the default
  # exposure (2 x 15 s, the paper); the moonlight colour factor c_b (REFERENCE.md section 5, 1 to start); the
  # twilight fit [r12, a, b, c] (rubin_sim skybrightness/twilight_func.py; i is the mean of Canon R and z).
  u: {cm: 22.967681, dcm_inf: 0.543325, k_atm: 0.470116, m_dark: 23.051983, lambda_eff_nm: 372.35,
      exposure_s: 15.0, nexp: 2, moon_colour: 1.0, twilight: [16.0, 22.962, 0.2859, 0.2999]}
  g: {cm: 24.582309, dcm_inf: 0.088310, k_atm: 0.212949, m_dark: 22.253839, lambda_eff_nm: 480.69,
      exposure_s: 15.0, nexp: 2, moon_colour: 1.0, twilight: [2.3856, 22.931, 0.2977, 0.3164]}
  r: {cm: 24.602134, dcm_inf: 0.043438, k_atm: 0.126369, m_dark: 21.197579, lambda_eff_nm: 622.15,
      exposure_s: 15.0, nexp: 2, moon_colour: 1.0, twilight: [1.7550, 22.201, 0.2986, 0.3289]}
  i: {cm: 24.541152, dcm_inf: 0.027510, k_atm: 0.095764, m_dark: 20.462795, lambda_eff_nm: 755.90,
      exposure_s: 15.0, nexp: 2, moon_colour: 1.0, twilight: [2.02250, 23.1405, 0.2993, 0.31445]}
  z: {cm: 24.371077, dcm_inf: 0.018530, k_atm: 0.068417, m_dark: 19.606305, lambda_eff_nm: 867.97,
      exposure_s: 15.0, nexp: 2, moon_colour: 1.0, twilight: [2.29, 24.08, 0.3, 0.3]}
  y: {cm: 23.840175, dcm_inf: 0.016283, k_atm: 0.171009, m_dark: 18.601512, lambda_eff_nm: 975.34,
      exposure_s: 15.0, nexp: 2, moon_colour: 1.0, twilight: [2.0, 24.08, 0.3, 0.3]}

observatory:
  # Telescope and camera kinematics (REFERENCE.md section 3: rubin_scheduler model_observatory/kinem_model.py
  # class defaults). Every value here describes the LSST; another telescope is described by changing them.
  # Mount axes move rest to rest with a jerk-limited (S-curve) profile; the slower axis sets the time.
