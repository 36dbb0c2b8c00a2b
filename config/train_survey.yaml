# Training set-up of the default theta (issue 12): the eDE of `train de` on an objective that scores the
# survey, not a proxy: the footprint balance (1 - the share of survey visits short of the region-band
# targets), the WFD pair success (first visits of a WFD cell paired inside [W1, W2]) and the open-shutter
# fraction (visits per unit of time); pair success counts up to 0.52 only (the requirement, with a margin), so
# beyond it time efficiency decides (an uncapped pair term traded 0.06 of open-shutter fraction for 0.1 of
# pairs, below the paper's 0.70); over four-week episodes (a lunation, so u and the bright-time filters
# both matter) under three weather seeds. theta1 stays 1 (homogeneity, paper 5.3.2); the other weights may go
# to 30 (the pair and band pulls need more than 10 against a 20-unit filter change). Reproduce with
#   build/fbsched --config config/train_survey.yaml train de --out theta.yaml --threads 2
train:
  objective: "footprint_balance:3,wfd_pair_success@0.52:4,open_shutter_fraction:4"
  episodes:
    start: ""
    nights: 28
    hours: 0.0
    seeds: [1, 2, 3]
  holdout:
    start: "2026-03-01"
    nights: 14
    seeds: [101]
  de:
    population: 16
    generations: 12
    seed: 1
    upper: 30.0
    # The search starts from the configured theta as one member (a hand-tuned (1, 11, 0.2, 8, 1, 1) when this
    # was run): a 16 x 12 search in 5 free dimensions is short, and it then cannot end below it.
    start_from_configured: true
# What the defaults were when the shipped theta was trained, so the command above reproduces it exactly (the
# result depends only on the seeds, not on threads or ranks): the hand-tuned start, and the first Table 6
# weights of GP and NES (the defaults have since scaled them by 1.3 and 0.75; the trained theta was kept, and
# a one-year run with it still gives a footprint balance of 0.989), and the footprint deficit counting visits
# (session 6 made it count depth, footprint_measure: depth, which moves visits between the cells of a band,
# not between bands or regions; the trained theta was kept: a year with it meets every issue 12 target and ten
# years bring the WFD depth variance from 0.021-0.023 to 0.006-0.008).
scheduler:
  theta: [1.0, 11.0, 0.2, 8.0, 1.0, 1.0]
  footprint_measure: visits
footprint:
  regions:
    - {name: SCP, dec_min_deg: -90.0, dec_max_deg: -62.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.161, 0.204, 0.215, 0.118, 0.120, 0.167]}
    - {name: GP, dec_min_deg: -90.0, dec_max_deg: 10.0, abs_gal_lat_max_deg: 10.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.165, 0.194, 0.170, 0.139, 0.141, 0.143]}
    - {name: WFD, dec_min_deg: -62.0, dec_max_deg: 2.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 90.0,
       weights: [0.303, 0.450, 1.0, 0.701, 0.568, 0.795]}
    - {name: NES, dec_min_deg: 2.0, dec_max_deg: 90.0, abs_gal_lat_max_deg: 90.0, abs_ecl_lat_max_deg: 10.0,
       weights: [0.0, 0.156, 0.390, 0.276, 0.230, 0.0]}
