"""The Python module (issue 14) against the command line: same configuration errors, same survey, same
metrics. Each test works in pytest's fresh tmp_path."""
import json
import os
import subprocess

import numpy as np
import pytest

import fbsched

CLI = os.environ["FBSCHED_CLI"]


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def test_error_is_a_value_error_with_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("sky_grid: {nside: 24}\n")
    with pytest.raises(fbsched.Error) as e:
        fbsched.Config(str(bad))
    assert isinstance(e.value, ValueError)
    r = cli("--config", str(bad), "config")
    assert r.returncode == 1
    assert r.stderr.strip() == "fbsched: error: " + str(e.value)
    with pytest.raises(fbsched.Error, match="unknown config key 'site.nope'"):
        fbsched.Config(overrides={"site": {"nope": 1}})
    with pytest.raises(fbsched.Error, match="2 values for 6 basis functions"):
        fbsched.simulate(config={"scheduler": {"theta": [1, 2]}}, nights=1)


def test_config_from_defaults_file_and_dict(tmp_path):
    assert fbsched.Config().dump() == cli("config", "--dump").stdout
    c = fbsched.Config(overrides={"scheduler": {"theta": [1, 2, 3, 4, 5, 6]}})
    assert c.flatten()["scheduler.theta"] == "[1, 2, 3, 4, 5, 6]"
    f = tmp_path / "c.yaml"
    f.write_text("sky_grid: {nside: 16}\n")
    assert fbsched.Config(str(f)).flatten()["sky_grid.nside"] == "16"
    assert "Config(path=None, overrides=None)" in fbsched.Config.__init__.__doc__


def test_simulate_gives_the_command_lines_survey_as_numpy_arrays(tmp_path):
    out = tmp_path / "py.db"
    run = fbsched.simulate(nights=2, seed=3, out=str(out))
    v = run.visits
    n = len(v["observationId"])
    assert n > 1000 and len(run) == n
    for col in ("fieldRA", "fieldDec", "observationStartMJD", "band", "fiveSigmaDepth", "airmass", "night"):
        assert len(v[col]) == n
    assert v["fieldRA"].dtype == np.float64 and v["night"].dtype == np.int32
    assert set(np.unique(v["band"])) <= set("ugrizy")
    assert np.all(np.diff(v["observationStartMJD"]) > 0)
    assert np.all((v["altitude"] >= 20.0) & (v["altitude"] <= 86.5))
    assert run.summary["visits"] == n
    assert sum(run.summary["visits_per_band"].values()) == n
    assert 0.0 < run.summary["open_shutter_fraction"] < 1.0
    # The same survey as `fbsched simulate` with the same seed, visit for visit.
    ref = tmp_path / "cli.db"
    assert cli("simulate", "--nights", "2", "--seed", "3", "--quiet", "--out", str(ref)).returncode == 0
    import sqlite3

    rows = sqlite3.connect(ref).execute(
        "SELECT fieldRA, observationStartMJD, band FROM observations ORDER BY observationId").fetchall()
    assert len(rows) == n
    assert np.array_equal(np.array([r[0] for r in rows]), v["fieldRA"])
    assert np.array_equal(np.array([r[1] for r in rows]), v["observationStartMJD"])
    assert [r[2] for r in rows] == list(v["band"])
    # The database written from Python is one the command line reads and resumes.
    assert not (tmp_path / ".py.db.partial").exists() and not (tmp_path / "py.db.lock").exists()
    r = cli("simulate", "--nights", "3", "--seed", "3", "--quiet", "--resume", "--out", str(out))
    assert r.returncode == 0, r.stderr


def test_metrics_is_the_command_lines_json(tmp_path):
    out = tmp_path / "m.db"
    fbsched.simulate(nights=1, out=str(out))
    py = fbsched.metrics(str(out), nside=16)
    r = cli("metrics", str(out), "--json", "--nside", "16")
    assert r.returncode == 0
    assert py == json.loads(r.stdout)
    assert py["regions"]["WFD"]["r"]["coadd_median"] > 20
    with pytest.raises(fbsched.Error, match="no such database"):
        fbsched.metrics(str(tmp_path / "none.db"))


def test_help_is_useful():
    assert "OpSim column" in fbsched.Run.visits.__doc__
    assert "KeyboardInterrupt" in fbsched.simulate.__doc__
    assert fbsched.__version__


def test_ctrl_c_raises_keyboard_interrupt_within_a_second_and_leaves_a_resumable_database(tmp_path):
    import signal
    import sys
    import time

    code = (
        "import fbsched, sys\n"
        "try:\n"
        "    fbsched.simulate(nights=365, out=sys.argv[1])\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
    )
    out = tmp_path / "long.db"
    p = subprocess.Popen([sys.executable, "-c", code, str(out)], stdout=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    time.sleep(3.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    stdout, _ = p.communicate(timeout=30)
    assert time.monotonic() - t0 < 1.0
    assert stdout.strip() == "interrupted"
    # As `fbsched simulate` killed: the committed nights, nothing partial, no lock; resumable.
    assert [p.name for p in tmp_path.iterdir()] == ["long.db"]
    import sqlite3

    con = sqlite3.connect(out)
    done = con.execute("SELECT COUNT(*) FROM nights").fetchone()[0]
    con.close()
    assert done >= 1
    r = cli("simulate", "--nights", str(done + 1), "--quiet", "--resume", "--out", str(out))
    assert r.returncode == 0, r.stderr
