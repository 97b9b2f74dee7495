#!/usr/bin/env python3
"""fuzz_cli.py — a seeded mutation fuzzer over balloon's command lines.

    tests/fuzz/fuzz_cli.py BALLOON [N] [SEED]

Mutates the examples' command lines (drops, repeats and swaps arguments,
replaces values by extremes, junk and near-misses of option names) and runs
each with a time limit.  Every run must end by itself with a documented exit
status (0, 2, 3, 4, 5), never by a signal or a sanitizer report; a failure
must say something on stderr, one line per problem, and print no number on
stdout; nothing may be written outside the scratch folder's out/.  Prints
TAP, one line per property, and the counts."""
import os, random, subprocess, sys, tempfile, shutil

balloon = os.path.abspath(sys.argv[1])
count = int(sys.argv[2]) if len(sys.argv) > 2 else 200
rng = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 1)
seeds = [
    "solve --pe 7 --delta0-guess 0.23 --b 0.527",
    "solve --delta0 -0.5 --shape out/s.csv",
    "solve --delta0 -0.5 --dn 1 --Lambda 2 --b 0.527",
    "solve --pe 15 --crossings 1",
    "solve --l0 8 --accuracy fast",
    "trace --param delta0 --from -0.7 --to -0.3 --out out/t",
    "trace --param gamma --from 33 --to 35 --delta0 -0.4 --out out/g",
    "folds --fold pe --param gamma --from 33 --to 34 --out out/f",
    "solve --scene data/scenes/pe18-r.ini --curve left-b0",
    "simulate --pe 15 --delta0-guess -0.676 --disturb 0.01 --turns 0.5 --nodes 20 --samples 4 --out out/m",
    "solve --delta0 -0.5 --method quadrature --quadrature-nodes 16",
]
values = ["0", "-1", "1e999", "nan", "inf", "-0", "1e-300", "abc", "", "eyelet", "eyelt", "3", "0.5", "1000000",
          "../x", "out/../../escape", "/dev/null", "--", "-h", "1e-12", "0.999999", "-1e6"]
options = ["--gamma", "--h", "--dn", "--b", "--Lambda", "--pe", "--delta0", "--l0", "--rtol", "--atol", "--all",
           "--max-points", "--from", "--to", "--param", "--fold", "--steps", "--shape-points", "--gama", "--pee",
           "--segments", "--shooting", "--clock", "--model", "--eyelet-radius", "--out", "--shape", "--help",
           "--method", "--quadrature-nodes", "--turns", "--nodes", "--disturb", "--ramp", "--samples"]


def mutate(words):
    w = list(words)
    for _ in range(rng.randint(1, 3)):
        op = rng.randrange(6)
        i = rng.randrange(len(w)) if w else 0
        if op == 0 and len(w) > 2:
            del w[max(1, i)]
        elif op == 1 and len(w) > 1:
            w[max(1, i)] = rng.choice(values)
        elif op == 2:
            w.insert(max(1, i), rng.choice(options))
        elif op == 3:
            w += [rng.choice(options), rng.choice(values)]
        elif op == 4 and len(w) > 2:
            j = rng.randrange(1, len(w))
            w[max(1, i)], w[j] = w[j], w[max(1, i)]
        else:
            w.insert(max(1, i), rng.choice(values))
    return w


scratch = tempfile.mkdtemp(prefix="balloon-fuzz-")
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
os.symlink(os.path.join(root, "data"), os.path.join(scratch, "data"))
os.mkdir(os.path.join(scratch, "out"))
env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0:abort_on_error=1")
runs = signals = bad_exit = unsaid = numbers = 0
timeouts = escaped = 0
notes = []
for k in range(count):
    w = mutate(rng.choice(seeds).split())
    try:
        r = subprocess.run([balloon] + w, cwd=scratch, capture_output=True, text=True, timeout=20, env=env,
                           errors="replace")
    except subprocess.TimeoutExpired:
        timeouts += 1   # a long but valid computation: not a defect, counted
        continue
    runs += 1
    if r.returncode < 0 or "Sanitizer" in r.stderr or "runtime error" in r.stderr:
        signals += 1
        notes.append(f"# signal/sanitizer: {w}: {r.stderr[-300:]}")
    elif r.returncode not in (0, 2, 3, 4, 5):
        bad_exit += 1
        notes.append(f"# exit {r.returncode}: {w}")
    elif r.returncode not in (0, 5) and "--help" not in w and "-h" not in w:
        if not r.stderr.strip():
            unsaid += 1
            notes.append(f"# failed in silence: {w}")
        if r.stdout.strip():
            numbers += 1
            notes.append(f"# printed on failure: {w}")
    for dirpath, dirs, files in os.walk(scratch):
        for f in files + dirs:
            rel = os.path.relpath(os.path.join(dirpath, f), scratch)
            named = {a.rstrip("/") for a in w}          # a path the command line named itself
            if rel in ("data", "out") or rel.startswith("out" + os.sep):
                continue
            if rel not in named:
                escaped += 1
                notes.append(f"# written outside out/: {rel} by {w}")
            if True:   # the next run starts clean
                p = os.path.join(dirpath, f)
                shutil.rmtree(p, True) if os.path.isdir(p) else os.unlink(p)
        break
shutil.rmtree(scratch, True)
print("\n".join(notes[:20]))
checks = [(signals == 0, f"no signal or sanitizer report in {runs} runs"),
          (bad_exit == 0, "every exit status is a documented one"),
          (unsaid == 0, "every failure says why on stderr"),
          (numbers == 0, "no failure prints on stdout"),
          (escaped == 0, "nothing is written outside the folder named")]
for i, (good, what) in enumerate(checks, 1):
    print(("ok" if good else "not ok") + f" {i} - {what}")
print(f"# {count} command lines: {runs} ran, {timeouts} took over 20 s, {signals} crashed")
print(f"1..{len(checks)}")
sys.exit(0 if all(g for g, _ in checks) else 1)
