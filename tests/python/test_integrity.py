"""Issue 23 from Python: whatever a Survey stores, every reader reads; bad arguments raise fbsched.Error
naming the argument; a plug-in cannot replace another in silence; a mask's shape is checked. Each test works
in pytest's fresh tmp_path."""
import os
import subprocess

import numpy as np
import pytest

import fbsched

CLI = os.environ["FBSCHED_CLI"]


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def first_decision(tmp_path):
    s = fbsched.Survey(nights=2, seed=1, out=str(tmp_path / "s.db"))
    d = s.next()
    assert d is not None
    return s, d


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"m5": float("inf")}, "fiveSigmaDepth"),
        ({"m5": 99.0}, "fiveSigmaDepth"),
        ({"exposure_s": -30.0}, "exposure_s"),
        ({"exposure_s": 0.0}, "exposure_s"),
        ({"dec_deg": 85.0}, "cannot be observed"),
    ],
)
def test_an_impossible_observed_visit_is_refused_and_the_database_stays_readable(tmp_path, kwargs, message):
    s, d = first_decision(tmp_path)
    args = {"ra_deg": d.ra_deg, "dec_deg": d.dec_deg, "band": d.band}
    args.update(kwargs)
    with pytest.raises(fbsched.Error, match=message):
        s.observe(**args)
    s.execute()  # the decision is still there to execute
    s.run()
    s.close()
    db = str(tmp_path / "s.db")
    for args in (["metrics", db], ["explain", db, "--visit", "0"]):
        r = cli(*args)
        assert r.returncode == 0, r.stderr
    r = cli("simulate", "--resume", "--nights", "3", "--quiet", "--out", db)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"seed": 2**63}, r"seed 9223372036854775808 is out of range"),
        ({"seed": -1}, "seed -1 is out of range"),
        ({"seed": "1"}, "seed: expected an int, got str"),
        ({"nights": "3"}, "nights: expected an int, got str"),
        ({"years": 1e-9}, "less than one night"),
        ({"years": "one"}, "years: expected a number, got str"),
    ],
)
def test_bad_arguments_name_the_argument(kwargs, message):
    for f in (fbsched.Survey, fbsched.simulate):
        with pytest.raises(fbsched.Error, match=message):
            f(**kwargs)


def test_a_plugin_name_taken_already_is_an_error_unless_replacing():
    with pytest.raises(fbsched.Error, match="basis function named 'slew' is registered already"):
        fbsched.register_basis_function("slew", lambda ctx: np.zeros(len(ctx.pairs)))
    fbsched.register_basis_function("integrity_once", lambda ctx: np.zeros(len(ctx.pairs)))
    with pytest.raises(fbsched.Error, match="registered already"):
        fbsched.register_basis_function("integrity_once", lambda ctx: np.ones(len(ctx.pairs)))
    fbsched.register_basis_function("integrity_once", lambda ctx: np.ones(len(ctx.pairs)), replace=True)
    with pytest.raises(fbsched.Error, match="constraint named 'integrity_c' is registered already"):
        fbsched.register_constraint("integrity_c", lambda ctx: np.ones((6, ctx.num_cells), dtype=bool))
        fbsched.register_constraint("integrity_c", lambda ctx: np.ones((6, ctx.num_cells), dtype=bool))


def test_a_transposed_constraint_mask_is_refused():
    fbsched.register_constraint("transposed", lambda ctx: np.ones((ctx.num_cells, 6), dtype=bool))
    names = fbsched.Config().flatten()["scheduler.constraints"].strip("[]").split(", ")
    with pytest.raises(fbsched.Error, match=r"shape \(bands, cells\) = \(6, \d+\), got shape \(\d+, 6\)"):
        fbsched.simulate(config={"scheduler": {"constraints": names + ["transposed"]}}, nights=1)


def test_an_alias_bomb_is_refused_at_once(tmp_path):
    lines = ['a: &a ["x","x","x","x","x","x","x","x","x"]']
    for prev, name in zip("abcdefgh", "bcdefghi"):
        lines.append(f"{name}: &{name} [" + ",".join([f"*{prev}"] * 9) + "]")
    (tmp_path / "bomb.yaml").write_text("\n".join(lines) + "\n")
    with pytest.raises(fbsched.Error, match="alias"):
        fbsched.Config(str(tmp_path / "bomb.yaml"))


def test_a_wrong_argument_type_names_the_argument(tmp_path):
    s, d = first_decision(tmp_path)
    with pytest.raises(fbsched.Error, match="ra_deg: expected a number, got str"):
        s.observe(ra_deg="ten", dec_deg=d.dec_deg, band=d.band)
    with pytest.raises(fbsched.Error, match="m5: expected a number or None, got str"):
        s.observe(ra_deg=d.ra_deg, dec_deg=d.dec_deg, band=d.band, m5="deep")
