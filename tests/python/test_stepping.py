"""Stepping a survey decision by decision, and basis functions and constraints written in Python (issue 14),
against the C++ simulator and the command line. Each test works in pytest's fresh tmp_path."""
import json
import os
import resource
import sqlite3
import subprocess

import numpy as np
import pytest

import fbsched

CLI = os.environ["FBSCHED_CLI"]
BUILTIN_BFS = ["slew", "revisit", "footprint", "band_deficit", "quality"]
# meridian's scale, as the C++ computes it (a float: |HA| h / 12 per radian).
K_MERIDIAN = np.float32(12.0 / 3.14159265358979323846 / 12.0)


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def step_all(survey):
    decisions = 0
    while survey.next() is not None:
        survey.execute()
        decisions += 1
    return decisions


def test_stepping_gives_the_simulators_survey_visit_for_visit(tmp_path):
    s = fbsched.Survey(nights=2, seed=5, out=str(tmp_path / "step.db"))
    assert s.night == 0 and s.nights == 2 and not s.done
    n = step_all(s)
    assert s.done and n >= len(s.visits["observationId"])
    run = fbsched.simulate(nights=2, seed=5)
    for col in ("observationStartMJD", "fieldRA", "fieldDec", "fiveSigmaDepth", "rotSkyPos", "slewTime"):
        assert np.array_equal(s.visits[col], run.visits[col]), col
    assert list(s.visits["band"]) == list(run.visits["band"])
    # The database it wrote is the command line's, visit for visit, and resumes like one.
    ref = tmp_path / "cli.db"
    assert cli("simulate", "--nights", "2", "--seed", "5", "--quiet", "--out", str(ref)).returncode == 0
    q = "SELECT observationStartMJD, fieldRA, band FROM observations ORDER BY observationId"
    assert sqlite3.connect(tmp_path / "step.db").execute(q).fetchall() == sqlite3.connect(ref).execute(q).fetchall()
    with pytest.raises(fbsched.Error, match="closed"):
        s.close()
        s.next()
    more = fbsched.simulate(nights=3, seed=5, out=str(tmp_path / "step.db"), resume=True)
    assert cli("simulate", "--nights", "3", "--seed", "5", "--quiet", "--resume", "--out", str(ref)).returncode == 0
    assert sqlite3.connect(tmp_path / "step.db").execute(q).fetchall() == sqlite3.connect(ref).execute(q).fetchall()
    assert len(more) == sqlite3.connect(ref).execute("SELECT COUNT(*) FROM observations").fetchone()[0]
    with pytest.raises(fbsched.Error, match="exists"):
        fbsched.Survey(nights=2, out=str(ref))
    fbsched.simulate(nights=1, seed=5, out=str(ref), force=True)
    assert sqlite3.connect(ref).execute("SELECT MAX(night) FROM nights").fetchone()[0] == 0


def test_conditions_and_policy_arrays_match_the_cpp_results(tmp_path):
    s = fbsched.Survey(nights=1, seed=3, explain=3)
    # The first survey (not deep drilling) decision of the night.
    d = s.next()
    while d.kind != "survey":
        s.execute()
        d = s.next()
    c = s.conditions()
    cells = len(c["ra_deg"])
    assert cells == 12 * 32 * 32
    for key in ("airmass", "sky_mag", "m5", "seeing_fwhm_eff"):
        assert c[key].shape == (cells, 6) and c[key].dtype == np.float32, key
    for key in ("alt_deg", "az_deg", "ha_deg"):
        assert c[key].shape == (cells,)
    # A visible cell's conditions are `fbsched sky`'s at the snapshot's time with the same weather seed.
    cell = d.cell
    r = cli("sky", "--mjd", repr(c["mjd"]), "--ra", repr(c["ra_deg"][cell]), "--dec", repr(c["dec_deg"][cell]),
            "--seed", "3", "--json")
    sky = json.loads(r.stdout)
    assert c["airmass"][cell, 0] == pytest.approx(sky["airmass"], abs=1e-4)
    for b, band in enumerate("ugrizy"):
        assert c["m5"][cell, b] == pytest.approx(sky["bands"][band]["m5"], abs=2e-3)
        assert c["sky_mag"][cell, b] == pytest.approx(sky["bands"][band]["sky_mag"], abs=2e-3)
        assert c["seeing_fwhm_eff"][cell, b] == pytest.approx(sky["bands"][band]["fwhm_eff_arcsec"], abs=1e-3)
    # Below the horizon: the documented sentinels.
    low = np.argmin(c["alt_deg"])
    assert np.isinf(c["airmass"][low, 0]) and np.isneginf(c["m5"][low, 0])
    p = s.policy()
    assert p["evaluated"] and p["basis_functions"][-1] == "meridian"
    m, k = p["phi"].shape
    assert k == 6 and p["features"].shape == (m, 7) and p["cost"].shape == (m,) and m > 100
    assert p["excluded"].shape == (cells, 6) and p["excluded"].dtype == np.uint8
    # The chosen pair is the argmin of theta . Phi, and its row is the decision's explanation.
    i = int(np.argmin(p["cost"]))
    assert (p["cells"][i], "ugrizy"[p["bands"][i]]) == (d.cell, d.band)
    theta = np.array(p["theta"], dtype=np.float64)
    assert np.allclose(p["phi"] @ theta, p["cost"], rtol=1e-5, atol=1e-4)
    e = d.explanation
    assert [e["phi"][n] for n in p["basis_functions"]] == pytest.approx(list(p["phi"][i]))
    assert [e["features"][f"f{j + 1}"] for j in range(7)] == pytest.approx(list(p["features"][i]), nan_ok=True)
    assert e["feasible"] == m and len(e["candidates"]) == 3
    assert p["excluded"][d.cell, "ugrizy".index(d.band)] == 0
    assert sum(e["excluded"].values()) == np.count_nonzero(p["excluded"])
    # The arrays are copies: the survey moving on leaves them as they were.
    before = c["m5"].copy()
    v = s.execute()
    assert v["band"] == d.band and v["observation_reason"] == "survey"
    for _ in range(50):
        s.next()
        s.execute()
    assert np.array_equal(before, c["m5"], equal_nan=True)


def test_observed_instead_is_recorded_and_the_policy_goes_on_from_it():
    s = fbsched.Survey(nights=1, seed=2)
    d = s.next()
    t0 = s.mjd
    # A target near the one chosen, in another loaded band.
    band = "g" if d.band != "g" else "r"
    v = s.observe(ra_deg=d.ra_deg, dec_deg=d.dec_deg + 1.0, band=band, mjd=t0 + 60 / 86400.0, m5=23.9,
                  note="ToO")
    assert v["observation_reason"] == "observed" and v["band"] == band and v["scheduler_note"] == "ToO"
    assert v["fiveSigmaDepth"] == 23.9 and v["observationStartMJD"] == pytest.approx(t0 + 60 / 86400.0)
    assert s.telescope["band"] == band
    assert s.mjd > v["observationStartMJD"]
    with pytest.raises(fbsched.Error, match="is not in"):
        s.observe(ra_deg=10, dec_deg=-30, band="r", mjd=t0)  # before now
    with pytest.raises(fbsched.Error, match="fieldDec"):
        s.observe(ra_deg=10, dec_deg=95, band="r")
    with pytest.raises(fbsched.Error, match="band"):
        s.observe(ra_deg=10, dec_deg=-30, band="q")
    with pytest.raises(fbsched.Error, match="cannot be observed.*altitude_low"):
        s.observe(ra_deg=(d.ra_deg + 180.0) % 360.0, dec_deg=-d.dec_deg, band=band)
    d = s.next()
    assert d.ok and d.mjd > v["observationStartMJD"]
    s.run()
    assert s.done and s.visits["observation_reason"][0] == "observed"


def test_a_python_basis_function_decides_exactly_as_its_cpp_twin():
    calls = []

    def py_meridian(ctx):
        calls.append(len(ctx.pairs))
        return np.abs(ctx.ha_rad[ctx.cells]) * K_MERIDIAN

    fbsched.register_basis_function("py_meridian", py_meridian)
    a = fbsched.simulate(config={"scheduler": {"basis_functions": BUILTIN_BFS + ["py_meridian"]}}, nights=2,
                         seed=4)
    b = fbsched.simulate(nights=2, seed=4)
    assert len(calls) >= len(a) > 1000
    assert np.array_equal(a.visits["observationStartMJD"], b.visits["observationStartMJD"])
    assert list(a.visits["band"]) == list(b.visits["band"])
    # A different Python cost changes the decisions: the meridian pull reversed.
    fbsched.register_basis_function("anti_meridian", lambda ctx: -np.abs(ctx.ha_rad[ctx.cells]) * K_MERIDIAN)
    c = fbsched.simulate(config={"scheduler": {"basis_functions": BUILTIN_BFS + ["anti_meridian"]}}, nights=2,
                         seed=4)
    assert np.median(np.abs(c.visits["observationStartLST"] - c.visits["fieldRA"])) != pytest.approx(
        np.median(np.abs(b.visits["observationStartLST"] - b.visits["fieldRA"])))
    assert np.median(c.visits["airmass"]) > np.median(b.visits["airmass"])


def test_a_python_constraint_excludes_what_it_says():
    names = fbsched.Config().flatten()["scheduler.constraints"].strip("[]").split(", ")
    fbsched.register_constraint("south_only", lambda ctx: np.broadcast_to(ctx.dec_rad < 0.0, (6, ctx.num_cells)))
    r = fbsched.simulate(config={"scheduler": {"constraints": names + ["south_only"]}}, nights=2, seed=6)
    survey = r.visits["science_program"] == "FBS"
    assert survey.sum() > 300
    # Dithering moves a pointing by up to the field-of-view radius from its cell's centre.
    assert r.visits["fieldDec"][survey].max() < 1.75 + 1.9
    fbsched.register_constraint("allow_all", lambda ctx: np.ones((6, ctx.num_cells), dtype=bool))
    a = fbsched.simulate(config={"scheduler": {"constraints": names + ["allow_all"]}}, nights=1, seed=6)
    b = fbsched.simulate(nights=1, seed=6)
    assert np.array_equal(a.visits["observationStartMJD"], b.visits["observationStartMJD"])


def test_plugin_errors_raise_with_the_message():
    fbsched.register_basis_function("short", lambda ctx: [1.0])
    with pytest.raises(fbsched.Error, match=r"basis function 'short' must return one number per pair"):
        fbsched.simulate(config={"scheduler": {"basis_functions": BUILTIN_BFS + ["short"]}}, nights=1)
    fbsched.register_basis_function("nan", lambda ctx: np.full(len(ctx.pairs), np.nan))
    with pytest.raises(fbsched.Error, match=r"basis function 'nan' returned nan"):
        fbsched.simulate(config={"scheduler": {"basis_functions": BUILTIN_BFS + ["nan"]}}, nights=1)

    def boom(ctx):
        raise RuntimeError("boom from Python")

    fbsched.register_basis_function("boom", boom)
    with pytest.raises(RuntimeError, match="boom from Python"):
        fbsched.simulate(config={"scheduler": {"basis_functions": BUILTIN_BFS + ["boom"]}}, nights=1)
    kept = []
    fbsched.register_basis_function("keeper", lambda ctx: kept.append(ctx) or np.zeros(len(ctx.pairs)))
    fbsched.simulate(config={"scheduler": {"basis_functions": BUILTIN_BFS + ["keeper"]}}, nights=1)
    with pytest.raises(fbsched.Error, match="only valid during the call"):
        kept[0].m5
    with pytest.raises(fbsched.Error, match="unknown name 'never_registered'"):
        fbsched.Config(overrides={"scheduler": {"basis_functions": BUILTIN_BFS + ["never_registered"]}})
    names = fbsched.Config().flatten()["scheduler.constraints"].strip("[]").split(", ")
    fbsched.register_constraint("wrong_shape", lambda ctx: np.ones(3, dtype=bool))
    with pytest.raises(fbsched.Error, match=r"constraint 'wrong_shape' must return a boolean mask"):
        fbsched.simulate(config={"scheduler": {"constraints": names + ["wrong_shape"]}}, nights=1)
    s = fbsched.Survey(nights=1)
    with pytest.raises(fbsched.Error, match="call next"):
        s.execute()
    with pytest.raises(fbsched.Error, match="call next"):
        s.policy()


def test_no_memory_growth_over_ten_thousand_decisions():
    def rss_kb():
        with open("/proc/self/status") as f:
            return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))

    s = fbsched.Survey(nights=60, seed=8)
    for _ in range(2000):  # warm up: every buffer at its working size
        d = s.next()
        d.explanation
        s.execute()
    before = rss_kb()
    for _ in range(10000):
        d = s.next()
        d.explanation
        s.conditions() if _ % 500 == 0 else None
        s.execute()
    grown_kb = rss_kb() - before
    # The visits kept for .visits grow by design (~400 bytes each); anything else would show far above.
    assert grown_kb < 10000 * 1.0 + 8000, grown_kb


def test_the_python_example_runs(tmp_path):
    import sys

    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python", "custom_basis_function.py")
    try:
        import healpy  # noqa: F401
        import matplotlib  # noqa: F401

        plot = []
    except ImportError:  # the Debian packages python3-healpy and python3-matplotlib (scripts/setup.sh)
        plot = ["--no-plot"]
    r = subprocess.run([sys.executable, example, "--out-dir", str(tmp_path), "--nights", "3", *plot],
                       capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    assert "WFD r co-added depth median" in r.stdout and "airmass_cost" in r.stdout
    assert (tmp_path / "default.db").exists() and (tmp_path / "airmass_cost.db").exists()
    if not plot:
        assert (tmp_path / "airmass_cost_coadd_r.png").stat().st_size > 10000


def test_train_de_with_a_python_objective_is_the_built_in_one_on_the_evaluator_threads(tmp_path):
    import threading

    cfg = {"train": {"episodes": {"nights": 1, "hours": 2.0, "seeds": [1, 2]}}}
    threads = set()

    def visits(v):  # U2, the number of visits, in Python
        threads.add(threading.get_ident())
        return float(len(v["observationId"]))

    seen = []
    py = fbsched.train_de(visits, config=cfg, threads=2, population=6, generations=2, seed=3,
                          progress=seen.append)
    cpp = fbsched.train_de("U2", config=cfg, threads=2, population=6, generations=2, seed=3)
    assert py["theta"] == cpp["theta"] and py["objective"] == cpp["objective"] > 50
    assert py["evaluations"] == 18 and len(py["history"]) == 3 and len(py["theta"]) == 6
    assert [g["generation"] for g in seen] == [0, 1, 2]
    assert threading.get_ident() not in threads and len(threads) >= 1
    with pytest.raises(fbsched.Error, match="must return a finite number"):
        fbsched.train_de(lambda v: "many", config=cfg, threads=2, population=5, generations=1)
    with pytest.raises(ZeroDivisionError):
        fbsched.train_de(lambda v: 1 / 0, config=cfg, threads=2, population=5, generations=1)
    with pytest.raises(fbsched.Error, match="unknown objective"):
        fbsched.train_de("no_such_objective", config=cfg, population=5, generations=1)


def test_the_context_documents_itself_and_carries_the_conditions():
    # Issue 28: every property says its units and shape; the context has the Sun, the Moon, seeing and cloud,
    # each cell's region and each pair's last visit.
    for name, prop in vars(fbsched.DecisionContext).items():
        if isinstance(prop, property):
            assert prop.__doc__ and len(prop.__doc__) > 10, name
    assert "lower is preferred" in fbsched.DecisionContext.__doc__
    assert "rewards" in fbsched.register_basis_function.__doc__
    seen = {}

    def probe(ctx):
        if not seen:
            seen.update(sun=ctx.sun_alt_rad, moon=ctx.moon_alt_rad, illum=ctx.moon_illumination,
                        seeing=ctx.seeing_fwhm500_arcsec, cloud=ctx.cloud, region=ctx.region,
                        names=ctx.region_names, last=ctx.last_visit_mjd, n=ctx.num_cells, mjd=ctx.mjd)
        return np.zeros(len(ctx.pairs))

    fbsched.register_basis_function("probe_context", probe)
    fbsched.simulate(config={"scheduler": {"basis_functions": BUILTIN_BFS + ["probe_context"]}}, nights=1, seed=3)
    assert -np.pi / 2 < seen["sun"] < np.radians(-11.9)  # night: the Sun below the night's limit
    assert -np.pi / 2 <= seen["moon"] <= np.pi / 2
    assert 0.0 <= seen["illum"] <= 1.0
    assert 0.2 < seen["seeing"] < 5.0 and 0.0 <= seen["cloud"] <= 1.0
    assert seen["region"].shape == (seen["n"],) and seen["region"].max() < len(seen["names"])
    assert "WFD" in seen["names"] and (seen["region"] == seen["names"].index("WFD")).sum() > 1000
    assert seen["last"].shape == (6, seen["n"])
    assert np.all((seen["last"] == -np.inf) | (seen["last"] <= seen["mjd"]))


def test_a_reported_start_bounds_the_recorded_slew():
    # Issue 28: a visit reported 33.7 s after the previous one ended, in another band, is recorded with the
    # 33.7 s the telescope took, not the model's 120 s filter change; without a start time, the model's slew.
    s = fbsched.Survey(nights=1, seed=2)
    d = s.next()
    first = s.execute()
    end = first["observationStartMJD"] + first["visitTime"] / 86400.0
    band = "g" if first["band"] != "g" else "r"
    v = s.observe(ra_deg=first["fieldRA"], dec_deg=first["fieldDec"] + 0.5, band=band,
                  mjd=end + 33.7 / 86400.0)
    assert v["slewTime"] == pytest.approx(33.7, abs=0.01)
    w = s.observe(ra_deg=v["fieldRA"], dec_deg=v["fieldDec"] + 0.5, band=first["band"])
    assert w["slewTime"] >= 120.0  # the model's filter change
