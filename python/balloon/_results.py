"""_results.py — what the calls return: records with the command line's
field names as attributes and as a dict, and numpy arrays."""

import json

import numpy as np


class Record:
    """A libballoon record (the JSON the command line writes): each field
    an attribute, .dict the whole of it (nested records as dicts)."""

    def __init__(self, fields):
        self.dict = fields

    def __getattr__(self, name):
        d = self.__dict__.get("dict", {})
        if name in d:
            v = d[name]
            return Record(v) if isinstance(v, dict) else v
        raise AttributeError(f"{type(self).__name__} has no field {name!r}")

    def __getitem__(self, key):
        return self.dict[key]

    def __contains__(self, key):
        return key in self.dict

    def keys(self):
        return self.dict.keys()

    def to_dict(self):
        return json.loads(json.dumps(self.dict))

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.dict))

    def __repr__(self):
        shown = ", ".join(f"{k}={v!r}" for k, v in list(self.dict.items())[:6] if not isinstance(v, (dict, list)))
        return f"{type(self).__name__}({shown}, ...)"


SHAPE_COLUMNS = ("s", "x", "y", "z", "r", "lambda", "p")


def write_files(folder, files):
    """Each file's text into folder, whole or not at all (a temporary
    beside it, then renamed); nothing is written outside folder."""
    import os
    import tempfile
    os.makedirs(folder, exist_ok=True)
    for name, text in files.items():
        path = os.path.join(folder, name)
        if os.path.islink(path):
            raise OSError(f"{path} is a symbolic link: not followed (the files go in {folder} only)")
        fd, tmp = tempfile.mkstemp(prefix=name + ".tmp.", dir=folder)
        try:
            with os.fdopen(fd, "w") as f:
                f.write(text)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise


class Solution(Record):
    """A steady balloon: solve's JSON fields (pe, lambda_e, l0, delta0, l1,
    alpha, beta, r_max, ..., parameters, shooting, cost, error_estimate)
    as attributes; .shape the profile's columns s, x, y, z, r, lambda, p as
    arrays (also .s, .x, .y, .z, .r, .p and .lambda_); .model the Model."""

    def __init__(self, fields, shape, model, cfg, text=None):
        super().__init__(fields)
        self._text = text
        self.shape = {c: np.ascontiguousarray(shape[:, k]) for k, c in enumerate(SHAPE_COLUMNS)}
        self.model = model
        self._cfg = cfg

    def save(self, json_path=None, shape_path=None):
        """The JSON `balloon solve` prints (the same text), and the shape as
        its --shape CSV (s,x,y,z,r,lambda,p, 17 digits), each written whole."""
        import os
        if json_path is not None:
            write_files(os.path.dirname(os.path.abspath(json_path)), {os.path.basename(json_path): self._text + "\n"})
        if shape_path is not None:
            cols = [self.shape[c] for c in SHAPE_COLUMNS]
            lines = ["s,x,y,z,r,lambda,p\n"] + [",".join("%.17g" % v for v in row) + "\n" for row in zip(*cols)]
            write_files(os.path.dirname(os.path.abspath(shape_path)), {os.path.basename(shape_path): "".join(lines)})

    @property
    def shot(self):
        """(pe, alpha, beta, l0): the launch that shoots this balloon."""
        d = self.dict
        return (d["pe"], d["alpha"], d["beta"], d["l0"])

    def __getattr__(self, name):
        if name in SHAPE_COLUMNS and name != "lambda":
            return self.__dict__["shape"][name]
        if name == "lambda_":
            return self.__dict__["shape"]["lambda"]
        return super().__getattr__(name)


class Special(Record):
    """One entry of special.json: .type ("fold", "branch_point",
    "stability_change"), .parameter, .delta0, .pe, .lambda_e, .l0, .alpha,
    .beta, .value, .error, .row, .branch, ...; a change's .kind, .located,
    .frequency, .growth_rate, .unstable_before, .unstable_after, .mode (the
    crossing mode's track within the trace) and .mode_shape; a located Hopf
    point's .criticality ("supercritical", "subcritical", "undecided",
    "nonsmooth" with .criticality_why), .lyapunov, .lyapunov_error and
    .lyapunov_elements (docs/stability.md, "Criticality")."""


class Rows:
    """branch.csv's columns by name, each a numpy array (rows["pe"])."""

    def __init__(self, columns):
        self._c = columns

    def __getitem__(self, name):
        return self._c[name]

    def __contains__(self, name):
        return name in self._c

    def __iter__(self):
        return iter(self._c)

    def keys(self):
        return self._c.keys()

    def __len__(self):
        first = next(iter(self._c.values()), None)
        return 0 if first is None else len(first)

    def to_pandas(self):
        import pandas   # only when asked for
        return pandas.DataFrame(self._c)

    def __repr__(self):
        return f"Rows({len(self)} rows: {', '.join(self._c)})"


_KIND_NAMES = np.array(["in-plane", "out-of-plane", "axial"], dtype=object)


def branch_columns(raw, param, stability):
    """The C half's columns as branch.csv's: names, integer columns, the
    continued parameter under its name, stability's only with stability."""
    out = {}
    for name in ("branch", "delta0", "pe", "lambda_e", "l0", "l1", "alpha", "beta", "r_max", "lambda_max",
                 "axis_crossings", "newton_iterations", "pe_error", "lambda_min", "delta1"):
        out[name] = raw[name]
    for name in ("branch", "axis_crossings", "newton_iterations"):
        out[name] = raw[name].astype(np.int64)
    if param not in ("delta0", "l0", "pe"):
        out[param] = raw["q"]
    if stability:
        out["stable"] = raw["stable"]
        out["unstable_count"] = raw["unstable_count"].astype(np.int64)
        out["max_re"] = raw["max_re"]
        out["omega"] = raw["omega"]
        mode = raw["leading_mode"].astype(np.int64)
        out["leading_mode"] = np.where(mode >= 0, _KIND_NAMES[np.clip(mode, 0, 2)], "")
        out["unresolved"] = raw["unresolved"]
    return out


class Branch:
    """A traced curve: .rows (branch.csv's columns), .special (special.json's
    entries), .end (how the first branch ended: "target", "max-points",
    "runaway", "stuck", "left", "edge", "stopped"), .complete, .reached,
    .param, .cost, .stable (the stable stretches, with stability), .dropped."""

    def __init__(self, columns, specials, info, stability, trace=None):
        self._trace = trace
        self.param = info["param"]
        self.rows = Rows(branch_columns(columns, self.param, stability))
        self.special = [Special(s) for s in specials]
        self.end = info["end"]
        self.complete = info["complete"]
        self.reached = info["reached"]
        self.cost = info["cost"]
        self.stable = info["stable"]
        self.dropped = info["dropped"]

    @property
    def run(self):
        """run.json's record: how it ended, the cost, the tolerances, the model."""
        return Record(json.loads(self._trace.run_record()))

    def save(self, folder):
        """branch.csv, special.json and run.json into folder (made if need
        be), each written whole or not at all: the files `balloon trace
        --out` writes, from the same code (libballoon's records)."""
        files = {"branch.csv": self._trace.branch_csv(), "special.json": self._trace.specials() + "\n",
                 "run.json": self._trace.run_record() + "\n"}
        write_files(folder, files)

    def folds(self):
        return [s for s in self.special if s.type == "fold"]

    def stability_changes(self):
        return [s for s in self.special if s.type == "stability_change"]

    def __repr__(self):
        return f"Branch({len(self.rows)} rows, {len(self.special)} special points, end={self.end!r})"


class Spectrum(Record):
    """`balloon stability`'s JSON as attributes (stable, unstable_count,
    unresolved, max_re, growth_rate, frequency, eigenvalues — the records —
    points, ...), and as arrays: .sigma (complex), .errors, .kinds, .nodes;
    .modes, with modes=True, one (points × 7) array per mode: s, Re φx,
    Re φy, Re φz, Im φx, Im φy, Im φz."""

    def __init__(self, fields, modes):
        super().__init__(fields)
        ev = fields["eigenvalues"]
        self.sigma = np.array([complex(e["re"], e["im"]) for e in ev], dtype=complex)
        self.errors = np.array([e["error"] for e in ev])
        self.kinds = [e["kind"] for e in ev]
        self.nodes = np.array([e["nodes"] for e in ev], dtype=np.int64)
        self.modes = modes


SERIES_COLUMNS = ("t", "turns", "pe", "r_max", "lambda_max", "energy", "axis_crossings", "distance", "h", "l0",
                  "Lambda_max", "front", "steps")
SNAPSHOT_COLUMNS = ("s", "x", "y", "z", "vx", "vy", "vz", "Lambda")


class Motion:
    """A balloon in motion: .series (series.csv's columns by name), .snapshot_t
    and .snapshots (k × nodes × 8: s, x, y, z, vx, vy, vz, Lambda), .events
    (the loop-count changes and axis passages), .complete, .energy_start,
    .energy_end, .steps, .disturbance, .start (the steady balloon)."""

    def __init__(self, raw, start, disturbance, sim=None, seconds=0.0, events_on=True):
        self._sim = sim
        self._seconds = seconds
        series = raw["series"]
        self.series = {c: np.ascontiguousarray(series[:, k]) for k, c in enumerate(SERIES_COLUMNS)}
        for c in ("axis_crossings", "steps"):
            self.series[c] = self.series[c].astype(np.int64)
        self.snapshot_t = raw["snapshot_t"]
        self.snapshots = raw["snapshots"]
        self.events = raw["events"]
        self.complete = raw["complete"]
        self.energy_start = raw["energy_start"]
        self.energy_end = float(self.series["energy"][-1])
        self.steps = raw["steps"]
        self.jacobians = raw["jacobians"]
        self.elements = raw["elements"]
        self.Lambda = raw["Lambda"]
        self.failure = raw["failure"]
        self.start = start
        self.disturbance = disturbance
        self._events_on = events_on

    @property
    def run(self):
        """run.json's record: the command line's fields, its start the Solution's record."""
        d = json.loads(self._sim.run_record(self._seconds))
        start = {k: v for k, v in self.start.to_dict().items() if k != "error_estimate"}
        start["cost"]["seconds"] = 0.0
        ordered = {}
        for k, v in d.items():
            ordered[k] = v
            if k == "Lambda":
                ordered["start"] = start
        return Record(ordered)

    def save(self, folder):
        """series.csv, snapshots.csv, events.csv (with events) and run.json
        into folder, each written whole: the CSVs are the bytes `balloon
        simulate --out` writes (libballoon's records)."""
        series, snaps, events = self._sim.files()
        files = {"series.csv": series, "snapshots.csv": snaps}
        if self._events_on:
            files["events.csv"] = events
        files["run.json"] = json.dumps(self.run.dict, indent=2) + "\n"
        write_files(folder, files)

    def __repr__(self):
        return (f"Motion({self.series['turns'][-1]:.4g} turns, {self.elements} elements, {self.steps} steps, "
                f"complete={self.complete})")


FOLD_COLUMNS = ("delta0", "pe", "lambda_e", "l0", "alpha", "beta", "error")


class FoldCurve:
    """A fold followed in a second parameter: .rows (folds.csv's columns:
    the parameter by its name, delta0, pe, lambda_e, l0, alpha, beta,
    error), .end ("complete", "steps", "lost"), .param."""

    _ENDS = {0: "complete", 1: "steps", 2: "lost", 3: "no-start", 4: "failed"}

    def __init__(self, rows, end, param):
        self.param = param
        cols = {param: np.ascontiguousarray(rows[:, 0])}
        for k, c in enumerate(FOLD_COLUMNS):
            cols[c] = np.ascontiguousarray(rows[:, k + 1])
        self.rows = Rows(cols)
        self.end = self._ENDS.get(end, str(end))

    def __repr__(self):
        return f"FoldCurve({len(self.rows)} folds in {self.param}, end={self.end!r})"


BOUNDARY_COLUMNS = ("delta0", "pe", "lambda_e", "l0", "alpha", "beta", "omega", "error")


class BoundaryCurve:
    """A Hopf point's stability boundary in a second parameter: .rows
    (boundary.csv's columns: the parameter by its name, delta0, pe,
    lambda_e, l0, alpha, beta, omega, error, PARAM_error, then lyapunov
    and lyapunov_error: each point's first Lyapunov coefficient, NaN where
    not computed or not smooth; others_unstable: the growing modes
    besides the crossing pair), .points (the points of codimension two:
    dicts of type ("generalised_hopf", "double_hopf", "fold_hopf"), the
    parameter, delta0, pe, omega, omega2, row, resolution and located),
    .end ("complete", "steps",
    "lost", "failed", "back": turned back to the parameter's start), .why
    (how it ended, in words), .param."""

    _ENDS = {0: "complete", 1: "steps", 2: "lost", 3: "no-start", 4: "failed", 5: "back"}

    def __init__(self, rows, end, param, why, points=()):
        self.param = param
        cols = {param: np.ascontiguousarray(rows[:, 0])}
        for k, c in enumerate(BOUNDARY_COLUMNS):
            cols[c] = np.ascontiguousarray(rows[:, k + 1])
        cols[f"{param}_error"] = np.ascontiguousarray(rows[:, 9])
        cols["lyapunov"] = np.ascontiguousarray(rows[:, 10])
        cols["lyapunov_error"] = np.ascontiguousarray(rows[:, 11])
        cols["others_unstable"] = np.ascontiguousarray(rows[:, 12])
        self.rows = Rows(cols)
        self.points = [dict(zip((param, "delta0", "pe", "omega", "row", "resolution", "located", "type", "omega2"), p))
                       for p in points]
        self.end = self._ENDS.get(end, str(end))
        self.why = why

    def __repr__(self):
        return f"BoundaryCurve({len(self.rows)} Hopf points in {self.param}, end={self.end!r})"


class MapResult:
    """Every fold and Hopf point of a seed curve followed in a second
    parameter (`balloon folds --map`): .rows (map.csv's columns: branch
    (the curve), the parameter by its name, delta0, pe, omega, error),
    .curves and .points (run.json's: each curve's kind, entry, to, points,
    reached, why; the points of codimension two), .labels (map-labels.csv's
    columns: each region label, a stretch of one unstable count on one
    sheet of a sample curve, and its check), .run (the whole of run.json),
    .param."""

    def __init__(self, rows, run, param, labels=None):
        self.param = param
        cols = {"branch": np.ascontiguousarray(rows[:, 0]).astype(int), param: np.ascontiguousarray(rows[:, 1])}
        for k, c in enumerate(("delta0", "pe", "omega", "error")):
            cols[c] = np.ascontiguousarray(rows[:, k + 2])
        self.rows = Rows(cols)
        names = ("sample", param, "sheet", "delta0_from", "delta0_to", "rows", "unstable", "delta0", "pe",
                 "check_unstable", "check_resolved", "agrees")
        whole = ("sample", "sheet", "rows", "unstable", "check_unstable", "check_resolved", "agrees")
        labels = np.zeros((0, len(names))) if labels is None else labels
        self.labels = Rows({c: np.ascontiguousarray(labels[:, k]).astype(int) if c in whole
                            else np.ascontiguousarray(labels[:, k]) for k, c in enumerate(names)})
        self.run = json.loads(run)
        self.curves, self.points = self.run["curves"], self.run["points"]

    def __repr__(self):
        return f"MapResult({len(self.curves)} curves in {self.param}, {len(self.points)} points)"
