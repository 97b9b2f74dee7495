#!/usr/bin/env python3
"""bench_motion_scipy.py — the string in motion by scipy's solve_ivp(method='BDF')
with the same discretisation (docs/motion.md: N elements, lumped nodes, the virgin
neo-Hookean law, no drag) and an exact sparse Jacobian, against `balloon simulate`:
one turn of the p_e = 15 balloon disturbed along its lowest mode, from the same
state (the simulation's t = 0 snapshot), at rtol = atol = 1e-6. Prints the times
and how far apart the two end states are. Needs numpy and scipy (Debian:
python3-scipy); without them it says so and exits 0.

    python3 bench/bench_motion_scipy.py build/balloon [N ...]
"""
import csv, json, math, os, subprocess, sys, tempfile, time

try:
    import numpy as np
    from scipy.integrate import solve_ivp
    from scipy.sparse import csc_matrix
except ImportError:
    print("numpy/scipy not installed (Debian: apt-get install python3-scipy): skipped")
    sys.exit(0)

balloon = sys.argv[1]
Ns = [int(a) for a in sys.argv[2:]] or [50, 100, 200]
gamma = 33.0


def snapshots(folder):
    rows = list(csv.DictReader(open(os.path.join(folder, "snapshots.csv"))))
    times = sorted({float(r["t"]) for r in rows})
    first = [r for r in rows if float(r["t"]) == times[0]]
    last = [r for r in rows if float(r["t"]) == times[-1]]
    pos = lambda rs: np.array([[float(r[c]) for c in ("x", "y", "z")] for r in rs])
    vel = lambda rs: np.array([[float(r[c]) for c in ("vx", "vy", "vz")] for r in rs])
    return pos(first), vel(first), pos(last), times[-1]


for N in Ns:
    out = tempfile.mkdtemp()
    t0 = time.perf_counter()
    subprocess.run([balloon, "simulate", "--pe", "15", "--delta0-guess", "-0.676", "--disturb", "1e-3", "--turns", "1",
                    "--samples", "1", "--nodes", str(N), "--out", out], capture_output=True, check=True)
    wall = time.perf_counter() - t0
    run = json.load(open(os.path.join(out, "run.json")))
    r0, v0, r_end, t_end = snapshots(out)
    l0 = run["start"]["l0"]
    hs = l0 / N
    top, bottom = r0[0].copy(), r0[-1].copy()
    n = N - 1

    def unpack(y):
        r = np.vstack([top, y[:3 * n].reshape(n, 3), bottom])
        return r, y[3 * n:].reshape(n, 3)

    def tension(d):
        length = np.linalg.norm(d, axis=1)
        lam = length / hs
        p = np.where(lam > 1, gamma / 3 * (lam - lam ** -2), 0.0)
        return p, lam, length

    def f(t, y):
        r, v = unpack(y)
        d = r[1:] - r[:-1]
        p, lam, length = tension(d)
        T = (p / length)[:, None] * d
        a = (T[1:] - T[:-1]) / hs
        a[:, 0] += 2 * v[:, 1] + r[1:-1, 0]
        a[:, 1] += -2 * v[:, 0] + r[1:-1, 1]
        return np.concatenate([v.ravel(), a.ravel()])

    def jac(t, y):
        r, v = unpack(y)
        d = r[1:] - r[:-1]
        p, lam, length = tension(d)
        slope = np.where(lam > 1, gamma / 3 * (1 + 2 * lam ** -3), 0.0)
        u = d / length[:, None]
        K = (p / length)[:, None, None] * (np.eye(3)[None] - u[:, :, None] * u[:, None, :]) \
            + (slope / hs)[:, None, None] * (u[:, :, None] * u[:, None, :])
        rows, cols, vals = [], [], []
        for i in range(n):                         # ṙ = v
            for c in range(3):
                rows.append(3 * i + c); cols.append(3 * n + 3 * i + c); vals.append(1.0)
        for i in range(n):                         # a_i by r_{i-1}, r_i, r_{i+1}, v_i
            blocks = [(i - 1, K[i] / hs), (i, -(K[i] + K[i + 1]) / hs + np.diag([1.0, 1.0, 0.0])), (i + 1, K[i + 1] / hs)]
            for k, B in blocks:
                if 0 <= k < n:
                    for a in range(3):
                        for c in range(3):
                            rows.append(3 * n + 3 * i + a); cols.append(3 * k + c); vals.append(B[a, c])
            for a, c, val in ((0, 1, 2.0), (1, 0, -2.0)):
                rows.append(3 * n + 3 * i + a); cols.append(3 * n + 3 * i + c); vals.append(val)
        return csc_matrix((vals, (rows, cols)), shape=(6 * n, 6 * n))

    y0 = np.concatenate([r0[1:-1].ravel(), v0[1:-1].ravel()])
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, t_end), y0, method="BDF", jac=jac, rtol=1e-6, atol=1e-6)
    scipy_s = time.perf_counter() - t0
    r_py, _ = unpack(sol.y[:, -1])
    apart = np.max(np.abs(r_py - r_end))
    ours = run["cost"]["integration_seconds"]   # the integration with its output, as scipy's
    print(f"N = {N:5d}: balloon simulate {1e3 * ours:8.1f} ms ({run['cost']['steps']} steps), "
          f"scipy BDF {1e3 * scipy_s:9.1f} ms ({sol.t.size - 1} steps, {sol.njev} Jacobians); "
          f"ratio {scipy_s / ours:6.1f}; end states {apart:.1e} apart (process {1e3 * wall:.0f} ms)")
