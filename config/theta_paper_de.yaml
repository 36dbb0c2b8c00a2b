# The paper's own policy with its eDE weights for U2 = visits over 10 nights (section 5.3.2; REFERENCE.md
# section 9): its five basis functions with Phi3 the bounded coverage ratio (`coverage`), s1 = 0.43 per minute
# and theta* = (1.00, 0.84, 0.99, 1.34, 3.04). Run it with
#   fbsched --config config/theta_paper_de.yaml simulate --out paper_de.db
scheduler:
  basis_functions: [slew, revisit, coverage, quality, meridian]
  theta: [1.00, 0.84, 0.99, 1.34, 3.04]
  slew_scale_per_min: 0.43
train:
  td:
    theta0: [5.0, 5.0, 5.0, 5.0, 5.0]
