"""Issue 26 from Python: Survey.add_too takes an event as too.events does; the next decision that can observe
a tile follows it up, recorded as a follow-up naming the event; the event is kept in the survey's database so
that a resumed survey has it; a bad event raises fbsched.Error naming the event. Each test works in pytest's
fresh tmp_path."""
import sqlite3

import pytest

import fbsched


def test_an_event_added_is_followed_up_and_kept(tmp_path):
    db = str(tmp_path / "s.db")
    s = fbsched.Survey(nights=2, seed=1, out=db)
    d = s.next()
    assert d is not None and d.kind != "too"
    row = s.add_too({"id": "NU-1", "mjd": d.mjd, "ra_deg": d.ra_deg, "dec_deg": min(d.dec_deg + 2.0, 89.0),
                     "radius_deg": 0.0, "sequence": "neutrino", "kind": "neutrino"})
    assert row["id"] == "NU-1" and row["tiles"] == 1
    assert row["visits_planned"] == 18  # u 1, g 4, z 1; r 1; g 4, r 1; g 4, r 1, z 1
    assert "observable" in row["outlook"] and "never" not in row["outlook"]
    with pytest.raises(fbsched.Error, match="event NU-1: the id is given twice"):
        s.add_too({"id": "NU-1", "mjd": d.mjd, "ra_deg": 1.0, "dec_deg": -30.0, "radius_deg": 0.0,
                   "sequence": "neutrino"})
    with pytest.raises(fbsched.Error, match="event X: unknown sequence 'nope'"):
        s.add_too({"id": "X", "mjd": d.mjd, "ra_deg": 1.0, "dec_deg": -30.0, "radius_deg": 0.0,
                   "sequence": "nope"})
    with pytest.raises(fbsched.Error, match="event Y: its alert"):
        s.add_too({"id": "Y", "mjd": 50000.0, "ra_deg": 1.0, "dec_deg": -30.0, "radius_deg": 0.0,
                   "sequence": "neutrino"})
    with pytest.raises(fbsched.Error, match="not JSON"):
        s.add_too({"id": "Z", "mjd": float("nan")})
    d2 = s.next()
    assert d2.kind == "too" and d2.band in ("u", "g", "z")
    v = s.execute()
    assert v["observation_reason"] == "too_neutrino" and v["target_name"] == "NU-1"
    s.run()
    con = sqlite3.connect(db)
    assert con.execute("SELECT id, source FROM too_events").fetchall() == [("NU-1", "python")]
    n = con.execute("SELECT COUNT(*) FROM observations WHERE target_name = 'NU-1'").fetchone()[0]
    assert n >= 1
    con.close()
    # Resumed for a third night: the event comes back from the database (its visits are replayed as its).
    more = fbsched.Survey(nights=3, seed=1, out=db, resume=True)
    more.run()
    con = sqlite3.connect(db)
    assert con.execute("SELECT COUNT(*) FROM too_events").fetchone()[0] == 1
    assert con.execute("SELECT MAX(night) FROM nights").fetchone()[0] == 2
