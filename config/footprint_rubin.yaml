# rubin_scheduler's current footprint weights (scheduler/utils/sky_area.py; REFERENCE.md section 7) on the
# paper's regions, instead of the defaults derived from the paper's Table 6:
#   fbsched --config config/footprint_rubin.yaml simulate ...
footprint:
  # The paper's regions (REFERENCE.md section 7). A cell belongs to the first region whose rule it meets:
  # dec_min_deg <= dec < dec_max_deg, |galactic b| < abs_gal_lat_max_deg, |ecliptic beta| < abs_ecl_lat_max_deg.
  # Relative visit weights per band u g r i z y (rubin scheduler/utils/sky_area.py).
  regions:
    - {name: SCP, dec_min_deg: -90.0, dec_max_deg: -62.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.1, 0.175, 0.1, 0.135, 0.046, 0.047]}
    - {name: GP, dec_min_deg: -90.0, dec_max_deg: 10.0, abs_gal_lat_max_deg: 10.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.093, 0.26, 0.26, 0.26, 0.26, 0.093]}
    - {name: WFD, dec_min_deg: -62.0, dec_max_deg: 2.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.35, 0.4, 1.0, 1.0, 0.9, 0.9]}
    - {name: NES, dec_min_deg: 2.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 10.0,
       weights: [0.0, 0.255, 0.33, 0.33, 0.23, 0.0]}
