"""test_balloon.py — the Python module against the command line, the
published balloons and its own promises: exceptions for every status,
the GIL released, interruption, no leak."""

import json
import math
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import balloon

DRAG = dict(dn=1, Lambda=2)            # the Fig. 3 drag curve's model (b = 0)


def run(exe, *args):
    out = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, check=True)
    return out.stdout


# ---- the published balloons (docs/model.md) ------------------------------------

@pytest.mark.parametrize("b,pe,delta0,l0,l1,guess", [
    (0.0, 15, -0.676, 5.9665, 10.1, -0.676),
    (0.527, 15, -0.689, 5.9206, 10.1, -0.689),
    (0.0, 7, 0.238, 13.123, 15.587, 0.238),
    (0.527, 7, 0.231, 13.004, 15.723, 0.231),
])
def test_published(b, pe, delta0, l0, l1, guess):
    s = balloon.solve(b=b, pe=pe, delta0_guess=guess)
    assert abs(s.delta0 - delta0) < 0.002
    assert abs(s.l0 - l0) < 0.005 * l0
    assert abs(s.l1 - l1) < 0.005 * l1
    assert s.first_integral_drift < 1e-6
    assert s.error_estimate.l0 < 1e-6 * s.l0


# ---- the same answers as the command line ----------------------------------------

def test_solve_equals_cli(exe):
    cli = json.loads(run(exe, "solve", "--pe", 7, "--delta0-guess", 0.23, "--dn", 1, "--Lambda", 2))
    s = balloon.solve(balloon.Model(**DRAG), pe=7, delta0_guess=0.23).to_dict()
    for d in (cli, s):
        d["cost"].pop("seconds")
    assert s == cli


def test_solve_all_and_shape(exe, tmp_path):
    cli = json.loads(run(exe, "solve", "--pe", 15, "--all", "--shape", tmp_path / "s.csv"))
    py = balloon.solve(pe=15, all=True)
    assert [p.l0 for p in py] == [c["l0"] for c in cli]
    csv = np.loadtxt(tmp_path / "s-1.csv", delimiter=",", skiprows=1)
    for k, c in enumerate(("s", "x", "y", "z", "r", "lambda", "p")):
        assert np.array_equal(py[0].shape[c], csv[:, k]), c
    assert np.array_equal(py[0].lambda_, csv[:, 5])
    py[0].save(tmp_path / "py.json", tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "s-1.csv").read_bytes()
    saved = json.load(open(tmp_path / "py.json"))
    saved["cost"].pop("seconds"), cli[0]["cost"].pop("seconds")
    assert saved == cli[0]


def test_trace_equals_cli(exe, tmp_path):
    run(exe, "trace", "--param", "delta0", "--from", -0.8, "--to", 0.45, "--dn", 1, "--Lambda", 2, "--b", 0.527,
        "--stability", "--out", tmp_path)
    br = balloon.trace(balloon.Model(b=0.527, **DRAG), param="delta0", span=(-0.8, 0.45), stability=True)
    cli = json.load(open(tmp_path / "special.json"))
    assert [s.dict for s in br.special] == cli
    assert br.end == "target" and br.complete
    csv = np.genfromtxt(tmp_path / "branch.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert len(br.rows) == len(csv)
    for name in csv.dtype.names:
        if name == "leading_mode":
            assert list(br.rows[name]) == list(csv[name])
        else:
            assert np.array_equal(br.rows[name], csv[name]), name
    assert br.stable and all(iv["from"] < iv["to"] for iv in br.stable)
    # saved: the same files, byte for byte (run.json but for its clock)
    br.save(tmp_path / "py")
    for name in ("branch.csv", "special.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / name).read_bytes(), name
    run_py, run_cli = json.load(open(tmp_path / "py" / "run.json")), json.load(open(tmp_path / "run.json"))
    for d in (run_py, run_cli):
        for k in ("seconds", "timing"):
            d.pop(k)
        d["stability"].pop("seconds")
        d["stability"].pop("criticality_seconds")
    assert run_py == run_cli and br.run.end == "target"


def test_trace_model_parameter(exe, tmp_path):
    run(exe, "trace", "--param", "gamma", "--from", 33, "--to", 50, "--delta0", -0.5, "--out", tmp_path)
    br = balloon.trace(param="gamma", span=(33, 50), delta0=-0.5)
    assert br.end == "target" and len(br.rows) > 10
    assert [s.dict for s in br.special] == json.load(open(tmp_path / "special.json"))
    assert np.array_equal(br.rows["gamma"],
                          np.genfromtxt(tmp_path / "branch.csv", delimiter=",", names=True)["gamma"])


def test_tracing_yields_rows_and_stops():
    tr = balloon.tracing(param="delta0", span=(-0.8, 0.2))
    rows = []
    for row in tr:
        rows.append(row)
        if len(rows) == 5:
            break
    assert len(rows) == 5 and rows[0]["delta0"] == pytest.approx(-0.8)
    assert all(a["delta0"] < b["delta0"] for a, b in zip(rows, rows[1:]))
    whole = balloon.trace(param="delta0", span=(-0.8, 0.2))
    assert [r["pe"] for r in rows] == list(whole.rows["pe"][:5])
    assert len(tr.branch().rows) >= 5


def test_stability_equals_cli(exe):
    cli = json.loads(run(exe, "stability", "--delta0", 0.1, "--dn", 1, "--b", 0.527, "--Lambda", 2, "--count", 8))
    sp = balloon.stability(balloon.solve(balloon.Model(b=0.527, **DRAG), delta0=0.1), count=8)
    d = sp.to_dict()
    cli.pop("seconds")
    assert d == cli
    assert np.array_equal(sp.sigma.real, [e["re"] for e in cli["eigenvalues"]])
    assert sp.stable == cli["stable"]


def test_stability_modes():
    sp = balloon.stability(delta0=-0.5, count=4, modes=True)
    assert len(sp.modes) == 4 and sp.modes[0].shape[1] == 7
    assert np.max(np.hypot(sp.modes[0][:, 1:4], sp.modes[0][:, 4:7])) == pytest.approx(1.0, abs=1e-12)


def test_simulate_equals_cli(exe, tmp_path):
    run(exe, "simulate", "--pe", 15, "--delta0-guess", -0.676, "--disturb", 0.02, "--turns", 1, "--nodes", 40,
        "--out", tmp_path)
    mo = balloon.simulate({"pe": 15, "delta0_guess": -0.676}, disturb=0.02, turns=1, nodes=40)
    csv = np.genfromtxt(tmp_path / "series.csv", delimiter=",", names=True)
    for name in csv.dtype.names:
        assert np.array_equal(mo.series[name], csv[name]), name
    snaps = np.loadtxt(tmp_path / "snapshots.csv", delimiter=",", skiprows=1)
    assert np.array_equal(mo.snapshots.reshape(-1, 8), snaps[:, 1:])
    assert np.array_equal(np.unique(snaps[:, 0]), mo.snapshot_t)
    run_json = json.load(open(tmp_path / "run.json"))
    assert mo.energy_end == run_json["energy_end"] and mo.complete
    # saved: the CSVs byte for byte, run.json's fields (but the clock, and the start's own profile sampling)
    mo.save(tmp_path / "py")
    for name in ("series.csv", "snapshots.csv", "events.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / name).read_bytes(), name
    saved = json.load(open(tmp_path / "py" / "run.json"))
    assert list(saved) == list(run_json)
    for d in (saved, run_json):
        for k in ("seconds", "integration_seconds"):
            d["cost"].pop(k)
        start = d.pop("start")
        assert start["pe"] == 15 and start["cost"]["seconds"] == 0
    assert saved == run_json


def test_folds_equals_cli(exe, tmp_path):
    run(exe, "folds", "--fold", "pe", "--param", "gamma", "--from", 33, "--to", 40, "--out", tmp_path)
    f = balloon.folds(fold="pe", param="gamma", span=(33, 40))
    csv = np.genfromtxt(tmp_path / "folds.csv", delimiter=",", names=True)
    for name in csv.dtype.names:
        if name == "error":     # folds.csv writes it to 4 digits
            assert np.allclose(f.rows[name], csv[name], rtol=1e-3, atol=0), name
        else:
            assert np.array_equal(f.rows[name], csv[name]), name
    assert f.end == "complete"


def test_folds_from_a_traced_fold_equals_cli(exe, tmp_path):
    """folds(from_special=, index=): the trace's model there and the fold's kind, as --from-special."""
    trace = tmp_path / "t"
    run(exe, "trace", "--gamma", 40, "--b", 0.6, "--Lambda", 2, "--dn", 0.5, "--param", "delta0",
        "--from", -0.7, "--to", 0.4, "--out", trace)
    for k in (1, 2):   # a fold in p_e, one in delta0
        out = tmp_path / f"f{k}"
        run(exe, "folds", "--from-special", trace / "special.json", "--index", k, "--param", "gamma",
            "--to", 40.5, "--out", out)
        f = balloon.folds(from_special=trace / "special.json", index=k, param="gamma", span=(None, 40.5))
        csv = np.genfromtxt(out / "folds.csv", delimiter=",", names=True)
        for name in ("gamma", "pe", "delta0", "l0"):
            assert np.array_equal(f.rows[name], csv[name]), (k, name)
    with pytest.raises(balloon.InvalidError, match="index: .* has 9 special points"):
        balloon.folds(from_special=trace / "special.json", index=9, param="gamma", span=(None, 41))
    with pytest.raises(ValueError, match="go together"):
        balloon.folds(from_special=trace / "special.json", param="gamma", span=(None, 41))


def test_hopf_boundary_equals_cli(exe, tmp_path):
    """folds(from_special=, index=) of a Hopf point: its stability boundary, as --from-special."""
    trace = tmp_path / "t"
    run(exe, "trace", "--param", "delta0", "--from", -0.2, "--to", -0.05, "--dn", 1, "--Lambda", 2, "--stability",
        "--out", trace)
    sp = json.load(open(trace / "special.json"))
    k = next(i for i, e in enumerate(sp) if e.get("kind") == "hopf")
    run(exe, "folds", "--from-special", trace / "special.json", "--index", k, "--param", "gamma", "--to", 34,
        "--out", tmp_path / "b")
    b = balloon.folds(from_special=trace / "special.json", index=k, param="gamma", span=(None, 34))
    csv = np.genfromtxt(tmp_path / "b" / "boundary.csv", delimiter=",", names=True)
    for name in csv.dtype.names:
        if name == "criticality":   # words: the sign of lyapunov (the Hopf points of this tongue are supercritical)
            assert (b.rows["lyapunov"] < 0).all()
        elif name.endswith("error"):   # boundary.csv writes them to 4 digits
            assert np.allclose(b.rows[name], csv[name], rtol=1e-3, atol=0), name
        else:
            assert np.array_equal(b.rows[name], csv[name]), name
    assert b.end == "complete" and b.why == "" and len(b.rows) > 5 and b.points == [] and (b.rows["others_unstable"] == 0).all()
    with pytest.raises(ValueError, match="from_special"):
        balloon.folds(fold="hopf", param="gamma", span=(33, 34), dn=1)
    # from a balloon and its mode (folds --guess FILE --mode-index K): the same boundary
    g = balloon.solve(balloon.Model(**DRAG), pe=4.39, delta0_guess=-0.084)
    bm = balloon.folds(balloon.Model(**DRAG), start=g, mode_index=1, param="gamma", span=(33, 34))
    assert abs(bm.rows["delta0"][0] - b.rows["delta0"][0]) < bm.rows["error"][0] + b.rows["error"][0]
    assert abs(bm.rows["delta0"][-1] - b.rows["delta0"][-1]) < bm.rows["error"][-1] + b.rows["error"][-1]
    with pytest.raises(ValueError, match="mode_index"):
        balloon.folds(balloon.Model(**DRAG), mode_index=1, param="gamma", span=(33, 34))


# ---- errors --------------------------------------------------------------------

@pytest.mark.parametrize("kw,exc,word", [
    (dict(gamma=-1, delta0=-0.5), ValueError, "gamma"),
    (dict(gamma="x", delta0=-0.5), TypeError, "gamma"),
    (dict(Lambda="eyelets", delta0=-0.5), ValueError, "Lambda"),
    (dict(Lambda=0.5, delta0=-0.5), ValueError, "Lambda"),
    (dict(rtol=1, delta0=-0.5), ValueError, "rtol"),
    (dict(delta0=1.5), ValueError, "delta0"),
    (dict(delta0=-0.5, l0=12), ValueError, "only one"),
    (dict(delta0=-0.5, delta0_guess=0.1), ValueError, "delta0_guess"),
    (dict(delta0=-0.5, method="quadrature", dn=1), ValueError, "method"),
    (dict(delta0=-0.5, shooting="double"), ValueError, "shooting"),
    (dict(delta0=-0.5, rtoll=1e-8), TypeError, "rtol"),
    (dict(), ValueError, "nothing to solve"),
])
def test_bad_input(kw, exc, word):
    with pytest.raises(exc, match=word):
        balloon.solve(**kw)


def test_library_statuses(exe):
    with pytest.raises(balloon.ImpossibleError) as e:
        balloon.solve(pe=0.1)
    assert isinstance(e.value, balloon.NotFoundError) and e.value.status == 109
    cli = subprocess.run([exe, "solve", "--delta0", "-0.5", "--rtol", "1e-14", "--Lambda", "5", "--b", "1"],
                         capture_output=True, text=True)
    with pytest.raises(balloon.ConvergenceError) as e:
        balloon.solve(delta0=-0.5, rtol=1e-14, Lambda=5, b=1)
    assert cli.returncode == 3 and cli.stderr.strip() == "balloon solve: " + str(e.value), (cli.stderr, str(e.value))
    assert isinstance(e.value, balloon.BalloonError) and e.value.status == 104
    assert f"residual {e.value.residual:.3e} " in cli.stderr
    with pytest.raises(balloon.UnboundedError):
        balloon.solve(delta0=0.9999999999)
    with pytest.raises(balloon.TooManyCrossingsError):
        balloon.solve(pe=1, h=1e4)
    for status, cls in [(100, balloon.InvalidError), (101, balloon.BalloonMemoryError), (102, balloon.SlackError),
                        (103, balloon.IntegrationError), (104, balloon.ConvergenceError), (105, balloon.FoldError),
                        (106, balloon.UnboundedError), (107, balloon.NotFoundError), (108, balloon.BalloonIOError),
                        (109, balloon.ImpossibleError), (110, balloon.TooManyCrossingsError),
                        (1, balloon.FunctionError), (2, balloon.ConvergenceError), (4, balloon.InvalidError)]:
        assert balloon.exception_for(status) is cls
    assert issubclass(balloon.InvalidError, ValueError) and issubclass(balloon.BalloonIOError, OSError)


def test_steps_fit_the_given_ones(exe, tmp_path):
    # h_max alone below the default h0: h0 follows it, as the command line's --h-max does
    run(exe, "trace", "--param", "delta0", "--from", -0.8, "--to", -0.5, "--h-max", 0.02, "--out", tmp_path)
    br = balloon.trace(param="delta0", span=(-0.8, -0.5), h_max=0.02)
    assert np.array_equal(br.rows["pe"], np.genfromtxt(tmp_path / "branch.csv", delimiter=",", names=True)["pe"])
    with pytest.raises(ValueError, match="h0"):
        balloon.trace(param="delta0", span=(-0.8, -0.5), h0=0.5, h_max=0.02)


def test_trace_bad_input():
    with pytest.raises(ValueError, match="span"):
        balloon.trace(param="delta0", span=(0.2, 0.2))
    with pytest.raises(ValueError, match="param"):
        balloon.trace(param="speed", span=(0, 1), l0=12)
    with pytest.raises(ValueError, match="hold exactly one"):
        balloon.trace(param="gamma", span=(33, 40))
    with pytest.raises(ValueError, match="stability"):
        balloon.trace(param="delta0", span=(-0.8, 0.2), stability=True, path_rtol=1e-6)
    with pytest.raises(ValueError, match="span"):
        balloon.trace(param="dn", span=(1, -1), l0=12)


# ---- threads, interruption, memory ------------------------------------------------

def test_gil_released_and_threads_agree():
    # one C call of seconds (every balloon of a length with drag): held, the GIL would stop
    # the main thread's ticks for all of it; released, they go on (a tick every ~ms)
    t = threading.Thread(target=lambda: balloon.solve(delta0=-0.5, all=True, **DRAG))
    ticks, t0 = 0, time.time()
    t.start()
    while t.is_alive():
        ticks += 1
        time.sleep(0.001)
    took = time.time() - t0
    assert took > 0.5 and ticks > 30 * took, (ticks, took)   # (about 900 a second measured; none if held)
    # two traces at once give what one gives
    kw = dict(param="delta0", span=(-0.8, 0.45), **DRAG)
    alone = balloon.trace(**kw)
    results = []
    threads = [threading.Thread(target=lambda: results.append(balloon.trace(**kw))) for _ in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(results) == 2
    for r in results:
        assert [s.dict for s in r.special] == [s.dict for s in alone.special]
        assert np.array_equal(r.rows["pe"], alone.rows["pe"])


def test_interrupt_stops_a_trace():
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.time()
    with pytest.raises(KeyboardInterrupt):
        balloon.trace(param="delta0", span=(-0.8, 0.45), stability=True, **DRAG)
    assert time.time() - t0 < 10
    timer.cancel()
    assert balloon.solve(delta0=-0.5).pe > 0   # the module still works


def test_interrupt_stops_a_long_solve():
    # every balloon of a length with drag: tens of seconds of scans and families
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.time()
    with pytest.raises(KeyboardInterrupt):
        balloon.solve(delta0=-0.3, all=True, **DRAG)
    assert time.time() - t0 < 5
    timer.cancel()
    assert balloon.exception_for(111) is balloon.InterruptedSearch


def test_interrupt_stops_a_simulation():
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        balloon.simulate({"pe": 15, "delta0_guess": -0.676}, disturb=0.02, turns=1000, nodes=40)
    timer.cancel()


def rss_kb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def test_no_leak_over_many_solves():
    for _ in range(100):
        balloon.solve(delta0=-0.5, shape_points=20)
    before = rss_kb()
    for _ in range(1000):
        balloon.solve(delta0=-0.5, shape_points=20)
    grown = rss_kb() - before
    assert grown < 4096, f"RSS grew by {grown} kB over 1000 solves"


# ---- scenes ------------------------------------------------------------------------

def test_run_scene_equals_batch(exe, tmp_path):
    scenes = os.path.join(os.path.dirname(__file__), "..", "..", "data", "scenes")
    for name in ("mullins", "pe18-r", "motion-release"):
        subprocess.run([exe, "batch", os.path.join(scenes, name + ".ini"), "--out", tmp_path], check=True,
                       capture_output=True)
        sc = balloon.run_scene(os.path.join(scenes, name + ".ini"))
        assert sc.name == name and sc.results
        for curve, res in sc.results.items():
            d = tmp_path / name / "curves" / curve
            if sc.kind == "trace":
                assert [s.dict for s in res.special] == json.load(open(d / "special.json")), curve
                csv = np.genfromtxt(d / "branch.csv", delimiter=",", names=True)
                assert np.array_equal(res.rows["pe"], csv["pe"]), curve
            elif sc.kind == "shapes":
                csv = np.loadtxt(d / "shape.csv", delimiter=",", skiprows=1)
                assert np.array_equal(res.x, csv[:, 1]), curve
            else:
                csv = np.genfromtxt(d / "series.csv", delimiter=",", names=True)
                assert np.array_equal(res.series["distance"], csv["distance"]), curve


def test_map_equals_cli_and_batch(exe, tmp_path):
    """map(): every fold and Hopf point of a seed followed, as `folds --map` and a map scene in batch."""
    ini = tmp_path / "m.ini"
    ini.write_text("[scene]\nkind = map\n[model]\ndn = 1\nLambda = 2\n[curve a]\nparam = gamma\nfrom = 33\n"
                   "to = 34\nseed-from = -0.2\nseed-to = 0.0\n")
    subprocess.run([exe, "batch", ini, "--out", tmp_path / "out"], check=True, capture_output=True)
    run(exe, "folds", "--map", "--param", "gamma", "--from", 33, "--to", 34, "--dn", 1, "--Lambda", 2,
        "--seed-from", -0.2, "--seed-to", 0.0, "--out", tmp_path / "cli")
    m = balloon.map(param="gamma", span=(33, 34), dn=1, Lambda=2, seed_span=(-0.2, 0.0))
    sc = balloon.run_scene(ini).results["a"]
    for d in (tmp_path / "cli", tmp_path / "out" / "m" / "curves" / "a"):
        csv = np.genfromtxt(d / "map.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
        for res in (m, sc):
            for name in ("branch", "gamma", "delta0", "pe", "omega"):
                assert np.array_equal(res.rows[name], csv[name]), (d, name)
        assert [c["entry"] for c in json.load(open(d / "run.json"))["curves"]] == [c["entry"] for c in m.curves]
    assert {c["kind"] for c in m.curves} == {"fold-pe", "fold-delta0", "hopf"} and all(c["why"] == "" for c in m.curves)
    # the region labels: map-labels.csv's, each checked by a spectrum of its middle balloon
    lab = np.genfromtxt(tmp_path / "cli" / "map-labels.csv", delimiter=",", names=True)
    for name in lab.dtype.names:
        assert np.array_equal(m.labels[name], lab[name]), name
    assert len(m.labels["sample"]) >= 5 and m.labels["agrees"].all() and set(m.labels["unstable"]) >= {0, 2}


def test_scene_sets_the_stability_points_cap(exe, tmp_path):
    """stability-points-cap in a trace scene's curve: batch and run_scene both trace with it."""
    ini = tmp_path / "cap.ini"
    ini.write_text("[scene]\nkind = trace\nstability = true\n[curve a]\nb = 0.527\nLambda = 2\nparam = pe\n"
                   "from = 7\nto = 6.5\ndelta0-guess = 0.23\nstability-points-cap = 32\n")
    subprocess.run([exe, "batch", ini, "--out", tmp_path / "o"], check=True, capture_output=True)
    d = tmp_path / "o" / "cap" / "curves" / "a"
    assert json.load(open(d / "run.json"))["stability"]["points_cap"] == 32
    csv = np.genfromtxt(d / "branch.csv", delimiter=",", names=True)
    res = balloon.run_scene(ini).results["a"]
    assert np.array_equal(res.rows["unresolved"], csv["unresolved"]) and csv["unresolved"].min() > 0
    # at the default cap the same rows resolve (the README's balloon needs 72 points)
    free = balloon.trace(b=0.527, Lambda=2, param="pe", span=(7, 6.5), delta0_guess=0.23, stability=True)
    assert free.rows["unresolved"].max() == 0


def test_run_scene_refuses_a_bad_scene(tmp_path):
    bad = tmp_path / "bad.ini"
    bad.write_text("[scene]\nkind = trace\n[curve a]\nparam = delta0\nfrom = 0\nto = 1\nrtol = 5\n")
    with pytest.raises(balloon.InvalidError, match=r"bad.ini:7: --rtol: must lie in"):
        balloon.run_scene(bad)
    good = os.path.join(os.path.dirname(__file__), "..", "..", "data", "scenes", "pe18-r.ini")
    with pytest.raises(ValueError, match="no \\[curve nope\\]"):
        balloon.run_scene(good, curves=["nope"])


# ---- the files the command line reads: a solve's JSON, a disturbance's shape --------------

def test_files_read_as_the_command_line_reads_them(exe, tmp_path):
    guess = tmp_path / "g.json"
    guess.write_text(run(exe, "solve", "--pe", 15, "--delta0-guess", -0.676))
    shape = tmp_path / "shape.csv"
    shape.write_text("s,dy\n0,0\n3,1\n5.9658279137,0\n")
    run(exe, "simulate", "--guess", guess, "--disturb", 0.01, "--disturb-shape", shape, "--turns", 0.5, "--nodes", 30,
        "--out", tmp_path / "cli")
    mo = balloon.simulate(str(guess), disturb=0.01, disturb_shape=shape, turns=0.5, nodes=30)
    csv = np.genfromtxt(tmp_path / "cli" / "series.csv", delimiter=",", names=True)
    assert np.array_equal(mo.series["distance"], csv["distance"])
    cli = json.loads(run(exe, "solve", "--guess", guess, "--l0", 6))
    py = balloon.solve(guess=guess, l0=6)
    assert py.pe == cli["pe"] and py.l0 == 6
    with pytest.raises(ValueError, match="nope.csv"):
        balloon.simulate(str(guess), disturb=0.01, disturb_shape=tmp_path / "nope.csv")
    bad = tmp_path / "bad.json"
    bad.write_text('{"alpha": 1}')
    with pytest.raises(balloon.InvalidError, match="no number 'pe'"):
        balloon.solve(guess=bad, l0=6)
