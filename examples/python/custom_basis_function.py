#!/usr/bin/env python3
"""A month of survey with a basis function written in Python, compared with the default policy through the
metrics, and the co-added r-band depth drawn with healpy and matplotlib.

    apt-get install python3-healpy python3-matplotlib      # Debian packages, once
    PYTHONPATH=build/python python3 examples/python/custom_basis_function.py --out-dir /tmp/month

The basis function, `airmass_cost`, is a cost per (cell, band) pair: the airmass above 1, so that the
policy prefers fields near the zenith more strongly than the default meridian term (paper Table 3, Phi5)
does. It replaces `meridian` in scheduler.basis_functions and keeps its weight theta.
"""
import argparse
import os

import numpy as np

import fbsched


def airmass_cost(ctx):
    """Phi = X - 1 for every pair the scheduler weighs (ctx.cells: their cells); vectorised numpy."""
    return ctx.airmass[ctx.cells] - 1.0


def coadd_map(visits, band, nside):
    """Co-added 5-sigma depth per HEALPix cell: 1.25 log10 sum 10^(0.8 m5) over the visits covering it."""
    import healpy as hp

    flux = np.zeros(hp.nside2npix(nside))
    sel = visits["band"] == band
    vec = hp.ang2vec(visits["fieldRA"][sel], visits["fieldDec"][sel], lonlat=True)
    for v, m5 in zip(vec, visits["fiveSigmaDepth"][sel]):
        flux[hp.query_disc(nside, v, np.radians(1.75))] += 10.0 ** (0.8 * m5)
    out = np.full(flux.size, hp.UNSEEN)
    seen = flux > 0
    out[seen] = 1.25 * np.log10(flux[seen])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default=".")
    ap.add_argument("--nights", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-plot", action="store_true", help="skip the healpy map")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)

    fbsched.register_basis_function("airmass_cost", airmass_cost)
    default = fbsched.Config()
    bfs = default.flatten()["scheduler.basis_functions"].strip("[]").split(", ")
    custom = {"scheduler": {"basis_functions": ["airmass_cost" if b == "meridian" else b for b in bfs]}}

    runs, metrics = {}, {}
    for name, config in (("default", None), ("airmass_cost", custom)):
        out = os.path.join(a.out_dir, f"{name}.db")
        runs[name] = fbsched.simulate(config=config, nights=a.nights, seed=a.seed, out=out, force=True)
        metrics[name] = fbsched.metrics(out, nside=32)

    print(f"{a.nights} nights, seed {a.seed}:        default   airmass_cost")
    for key in ("visits", "open_shutter_fraction", "median_airmass", "wfd_pair_success"):
        print(f"  {key:28s} {runs['default'].summary[key]:10.3f} {runs['airmass_cost'].summary[key]:12.3f}")
    for band in "ugrizy":
        d = [metrics[n]["regions"]["WFD"][band]["coadd_median"] for n in runs]
        d = ["none" if x is None else f"{x:.2f}" for x in d]  # None: a band with no visit yet
        print(f"  WFD {band} co-added depth median  {d[0]:>10s} {d[1]:>12s}")

    if a.no_plot:
        return
    import healpy as hp
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for name, run in runs.items():
        m = coadd_map(run.visits, "r", 64)
        hp.mollview(m, title=f"{name}: r-band co-added depth, {a.nights} nights", unit="mag", cmap="viridis",
                    min=np.percentile(m[m != hp.UNSEEN], 5) if np.any(m != hp.UNSEEN) else None)
        hp.graticule(dpar=30, dmer=60)
        path = os.path.join(a.out_dir, f"{name}_coadd_r.png")
        plt.savefig(path, dpi=110)
        plt.close("all")
        print("wrote", path)


if __name__ == "__main__":
    main()
