# The paper's own policy with its TD-learning weights (section 5.3.1; REFERENCE.md section 9): its five basis
# functions with Phi3 the bounded coverage ratio (`coverage`), s1 = 0.43 per minute and theta* = (8.18, 1.04,
# 3.26, 7.59, 1.13). The default before issue 12. On this model it keeps to one filter a night: a one-year run
# takes almost only r and z (the paper's Phi3 cannot pay for a filter change). Run it with
#   fbsched --config config/theta_paper_td.yaml simulate --out paper_td.db
scheduler:
  basis_functions: [slew, revisit, coverage, quality, meridian]
  theta: [8.18, 1.04, 3.26, 7.59, 1.13]
  slew_scale_per_min: 0.43
train:
  td:
    theta0: [5.0, 5.0, 5.0, 5.0, 5.0]
