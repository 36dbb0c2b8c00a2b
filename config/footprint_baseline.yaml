# The Rubin v4/v5 baseline footprint (issue 25) as region rules, built from the published parameters of
# rubin_scheduler's current map (scheduler/utils/sky_area.py, CurrentAreaMap = Phase3AreaMap; REFERENCE.md
# section 12), in its order: a cell takes the first rule it meets, as a pixel takes the first label there.
#   build/fbsched --config config/footprint_baseline.yaml footprint        (regions and areas)
#   build/fbsched --config config/footprint_baseline.yaml simulate ...
# Weights per band u g r i z y are the map's band ratios (Phase3AreaMap.return_maps), relative to WFD r = 1.
#
# The dust cut. rubin's low-dust WFD is where the SFD E(B-V) map, smoothed by 10 deg, is below 0.199; no dust
# map can be read here (no downloads), so the stand-in is a galactic latitude cut |b| >= 12 deg, the cut at
# which the rules below give the published low-dust WFD area (about 17,800 deg2, REFERENCE.md section 12):
# `fbsched --config config/footprint_baseline.yaml footprint --nside 64` prints 17,819 deg2 (11 deg: 18,2xx,
# 13 deg: 17,450). It is the published area of the footprint being reproduced (an input), not a result of
# any survey. A latitude cut
# keeps dusty patches away from the plane (Orion, Ophiuchus) in WFD and drops clean ones near it; the
# Magellanic Clouds, the bulge and Virgo are regions of their own as in rubin's map.
# Left out: the Euclid-overlap patch (it needs Euclid's contour file).
footprint:
  regions:
    # LMC (80.894, -69.756) r 6 deg and SMC (13.187, -72.829) r 4 deg (Phase3AreaMap), and rubin's bridge
    # between them: RA between the two centres, dec within the discs' extent (-76.83 to -63.76 deg).
    - {name: MC, dec_min_deg: -90.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.65, 0.65, 1.1, 1.1, 0.34, 0.35],
       discs: [{ra_deg: 80.893860, dec_deg: -69.756126, radius_deg: 6.0},
               {ra_deg: 13.186588, dec_deg: -72.828599, radius_deg: 4.0}]}
    - {name: MC, dec_min_deg: -76.83, dec_max_deg: -63.76, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       ra_min_deg: 13.186588, ra_max_deg: 80.893860, weights: [0.65, 0.65, 1.1, 1.1, 0.34, 0.35]}
    # Low-dust WFD: dec -70 to +15, and with adjust_halves 12 only to +3 in the southern galactic half.
    - {name: WFD, dec_min_deg: -70.0, dec_max_deg: 15.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       abs_gal_lat_min_deg: 12.0, gal_lat_min_deg: 0.0, weights: [0.35, 0.4, 1.0, 1.0, 0.9, 0.9]}
    - {name: WFD, dec_min_deg: -70.0, dec_max_deg: 3.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       abs_gal_lat_min_deg: 12.0, gal_lat_max_deg: 0.0, weights: [0.35, 0.4, 1.0, 1.0, 0.9, 0.9]}
    # Virgo (186.75, 12.717) r 8.75 deg, at WFD's weights.
    - {name: Virgo, dec_min_deg: -90.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.35, 0.4, 1.0, 1.0, 0.9, 0.9], discs: [{ra_deg: 186.75, dec_deg: 12.717, radius_deg: 8.75}]}
    # The "bulgy" Galactic plane of v3.0 and later (Phase3AreaMap.add_bulgy): eleven discs chosen to match the
    # SMWLV working group's map. (The older bulge, SkyAreaGenerator's diamond between l 335 and 25 deg, 12 deg
    # wide at l = 0 and 4 at the ends, is gal_lon_min_deg: 335, gal_lon_max_deg: 25, gal_lat_centre_width_deg:
    # 12, gal_lat_end_width_deg: 4.)
    - {name: bulge, dec_min_deg: -90.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.17, 0.93, 0.98, 0.98, 0.93, 0.21],
       discs: [{ra_deg: 100.90, dec_deg: 9.55, radius_deg: 3.0}, {ra_deg: 84.92, dec_deg: -5.71, radius_deg: 3.0},
               {ra_deg: 266.3, dec_deg: -29.0, radius_deg: 17.0}, {ra_deg: 279.0, dec_deg: -13.0, radius_deg: 10.0},
               {ra_deg: 256.0, dec_deg: -45.0, radius_deg: 11.0}, {ra_deg: 155.0, dec_deg: -56.5, radius_deg: 6.5},
               {ra_deg: 172.0, dec_deg: -62.0, radius_deg: 5.0}, {ra_deg: 190.0, dec_deg: -65.0, radius_deg: 5.0},
               {ra_deg: 210.0, dec_deg: -64.0, radius_deg: 5.0}, {ra_deg: 242.0, dec_deg: -58.0, radius_deg: 6.5},
               {ra_deg: 225.0, dec_deg: -60.0, radius_deg: 6.5}]}
    # NES: ecliptic latitude -10 to +10, or north of dec 0 below +10, away from the Galactic centre (galactic
    # longitude 45 to 315 deg); no u or y.
    - {name: NES, dec_min_deg: -90.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 10.0,
       gal_lon_min_deg: 45.0, gal_lon_max_deg: 315.0, weights: [0.0, 0.255, 0.33, 0.33, 0.23, 0.0]}
    - {name: NES, dec_min_deg: 0.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       ecl_lat_max_deg: 10.0, gal_lon_min_deg: 45.0, gal_lon_max_deg: 315.0,
       weights: [0.0, 0.255, 0.33, 0.33, 0.23, 0.0]}
    # The dusty plane (dec up to +15, the rest of |b| < 12), under the paper's name for it.
    - {name: GP, dec_min_deg: -90.0, dec_max_deg: 15.0, abs_gal_lat_max_deg: 12.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.093, 0.26, 0.26, 0.26, 0.26, 0.093]}
    # The south celestial pole cap, dec below -60.
    - {name: SCP, dec_min_deg: -90.0, dec_max_deg: -60.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.1, 0.175, 0.1, 0.135, 0.046, 0.047]}
scheduler:
  # Every region its rules: the WFD-like regions (MC, Virgo, bulge) as WFD (nightly cap 3, pairs, no u/y
  # second visit); NES as in the paper (no u/y); GP and SCP one visit a night.
  regions:
    - {region: WFD, nightly_cap: 3, pairs: true, no_uy: false, no_uy_second_visit: true}
    - {region: MC, nightly_cap: 3, pairs: true, no_uy: false, no_uy_second_visit: true}
    - {region: Virgo, nightly_cap: 3, pairs: true, no_uy: false, no_uy_second_visit: true}
    - {region: bulge, nightly_cap: 3, pairs: true, no_uy: false, no_uy_second_visit: true}
    - {region: NES, nightly_cap: 3, pairs: true, no_uy: true, no_uy_second_visit: false}
    - {region: GP, nightly_cap: 1, pairs: false, no_uy: false, no_uy_second_visit: false}
    - {region: SCP, nightly_cap: 1, pairs: false, no_uy: false, no_uy_second_visit: false}
