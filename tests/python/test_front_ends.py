"""Issue 24: one assembly of a survey run, so every front end gives the same survey. The observations and
nights tables of the default survey over a few nights, hashed, through the command line (`simulate`), Python
(`fbsched.simulate`), an ensemble realisation (`ensemble --keep-db`) and a service replay (`serve` and
`replay`): identical. The service records a night when a visit of a later night arrives and knows the
telescope's busy time, not the dome's open time, so its nights table is compared without open_s and without
its last night. Each test works in pytest's fresh tmp_path."""
import hashlib
import os
import socket
import sqlite3
import subprocess
import time

import fbsched

CLI = os.environ["FBSCHED_CLI"]
NIGHTS = 3
SEED = 4


def table_hash(db, sql):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    h = hashlib.md5()
    for row in con.execute(sql):
        h.update(repr(row).encode())
    con.close()
    return h.hexdigest()


OBS = "SELECT * FROM observations ORDER BY observationId"
NIGHTS_ALL = "SELECT * FROM nights ORDER BY night"
NIGHTS_SERVICE = "SELECT night, start_mjd, end_mjd, status, visits FROM nights WHERE night < {} ORDER BY night"


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def test_the_four_front_ends_give_the_same_survey(tmp_path):
    cli_db = str(tmp_path / "cli.db")
    r = subprocess.run([CLI, "simulate", "--nights", str(NIGHTS), "--seed", str(SEED), "--quiet", "--out", cli_db],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr

    py_db = str(tmp_path / "py.db")
    fbsched.simulate(nights=NIGHTS, seed=SEED, out=py_db)

    ens = tmp_path / "ens"
    r = subprocess.run([CLI, "ensemble", "--out", str(ens), "--seeds", str(SEED), "--nights", str(NIGHTS),
                        "--nside", "16", "--keep-db", "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    ens_dbs = list((ens / "db").glob("*.db"))
    assert len(ens_dbs) == 1, ens_dbs

    served = str(tmp_path / "served.db")
    token = tmp_path / "token"
    token.write_text("front-ends-token-123\n")
    token.chmod(0o600)
    port = free_port()
    server = subprocess.Popen([CLI, "serve", "--db", served, "--listen", f"127.0.0.1:{port}", "--token-file",
                               str(token), "--seed", str(SEED), "--quiet"], stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(100):
            if os.path.exists(served):
                break
            time.sleep(0.1)
        r = subprocess.run([CLI, "replay", "--url", f"http://127.0.0.1:{port}", "--token-file", str(token),
                            "--nights", str(NIGHTS), "--seed", str(SEED), "--quiet"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    finally:
        server.terminate()
        server.wait(timeout=30)

    want = table_hash(cli_db, OBS)
    assert table_hash(py_db, OBS) == want
    assert table_hash(str(ens_dbs[0]), OBS) == want
    assert table_hash(served, OBS) == want
    assert table_hash(py_db, NIGHTS_ALL) == table_hash(cli_db, NIGHTS_ALL)
    assert table_hash(str(ens_dbs[0]), NIGHTS_ALL) == table_hash(cli_db, NIGHTS_ALL)
    last = NIGHTS - 1
    assert table_hash(served, NIGHTS_SERVICE.format(last)) == table_hash(cli_db, NIGHTS_SERVICE.format(last))
