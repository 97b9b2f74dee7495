"""balloon — the steady balloons of a rotating rubber string, from Python.

The same engine as the `balloon` command line (libballoon), with its
names and defaults: keywords are the options with '-' as '_' (gamma, h,
dn, b, Lambda, eyelet_radius, accuracy, rtol, delta0_guess, ...), the
model kind is kind=, a range span=(from, to), a starting balloon start=.

    import balloon
    m = balloon.Model(dn=1, Lambda=2)
    sol = balloon.solve(m, pe=7, delta0_guess=0.23)
    br = balloon.trace(m, param="delta0", span=(-0.8, 0.45), stability=True)
    br.rows["pe"], br.special[0].type, br.end

Errors are exceptions: ValueError/TypeError naming the keyword at fault,
balloon.ConvergenceError (with .residual) for a solve that does not
converge, and one exception class per library status (balloon.BalloonError
is their base).  Long calls release the GIL; a trace or a simulation
stops at Ctrl-C (KeyboardInterrupt) after the step it is in.  docs/python.md
is the guide."""

import math
import os

from . import _balloon
from . import _options as _o
from ._errors import (BalloonError, BalloonIOError, BalloonMemoryError, ConvergenceError, FoldError,
                      FunctionError, ImpossibleError, IntegrationError, InterruptedSearch, InvalidError,
                      NotFoundError, SlackError,
                      TooManyCrossingsError, UnboundedError, exception_for, _factory)
from ._results import BoundaryCurve, Branch, FoldCurve, MapResult, Motion, Record, Rows, Solution, Special, Spectrum, branch_columns

__all__ = ["Model", "solve", "trace", "tracing", "stability", "simulate", "folds", "run_scene", "Scene", "Solution", "Branch",
           "Special", "Spectrum", "Motion", "FoldCurve", "BoundaryCurve", "MapResult", "Rows", "Record", "BalloonError", "InvalidError",
           "ConvergenceError", "FoldError", "UnboundedError", "NotFoundError", "ImpossibleError",
           "TooManyCrossingsError", "SlackError", "IntegrationError", "BalloonIOError", "BalloonMemoryError",
           "FunctionError", "InterruptedSearch", "exception_for", "__version__"]

__version__ = _balloon.version
_balloon.set_error_factory(_factory)


class Model:
    """A scene's physics (docs/model.md): gamma = Y/(ρa²Ω²) [33], h the
    eyelet height [10], dn the drag coefficient [0], b the softening [0],
    Lambda a number ≥ 1 or "eyelet" (Λ = λ_e) ["eyelet"], eyelet_radius
    [1], kind "auto" | "planar" | "drag" ["auto": planar without drag]."""

    __slots__ = tuple(_o.MODEL_DEFAULTS)

    def __init__(self, gamma=33.0, h=10.0, dn=0.0, b=0.0, Lambda="eyelet", eyelet_radius=1.0, kind="auto"):
        values = _o.model_values({"gamma": gamma, "h": h, "dn": dn, "b": b, "Lambda": Lambda,
                                  "eyelet_radius": eyelet_radius, "kind": kind})
        for k, v in values.items():
            object.__setattr__(self, k, v)

    def __setattr__(self, name, value):
        raise AttributeError("a Model does not change: make another (Model.replace)")

    def as_dict(self):
        return {k: getattr(self, k) for k in self.__slots__}

    def replace(self, **kw):
        d = self.as_dict()
        d.update(kw)
        return Model(**d)

    @property
    def planar(self):
        return self.kind == "planar" or (self.kind == "auto" and self.dn == 0.0)

    def __eq__(self, other):
        return isinstance(other, Model) and self.as_dict() == other.as_dict()

    def __repr__(self):
        return "Model(" + ", ".join(f"{k}={getattr(self, k)!r}" for k in self.__slots__) + ")"


def _model_of(cfg):
    return Model(gamma=cfg["gamma"], h=cfg["h"], dn=cfg["dn"], b=cfg["b"],
                 Lambda="eyelet" if cfg["Lambda"] is None else cfg["Lambda"], eyelet_radius=cfg["eyelet_radius"],
                 kind={v: k for k, v in _o.KINDS.items()}[cfg["kind"]])


_SHOOTINGS = {"single": 0, "multiple": 1, "auto": 2}


def solve(model=None, **kw):
    """One steady balloon (or, with all=True, a list of every one found),
    as `balloon solve`: give delta0 or l0 (the balloon reached from the
    straight string at that length), or pe (with delta0_guess: the one of
    that tension nearest Δ0; without: the shortest string), or guess (a
    Solution, or (pe, alpha, beta, l0)) to start Newton from.  Options:
    crossings, l0_max, shooting ("single" | "multiple" | "auto"),
    segments, max_growth, shape_points [201], and the model and accuracy
    keywords.  Returns a Solution: solve's JSON fields, the shape as
    arrays, and its error estimate."""
    cfg = _o.config(model, kw, "solve")
    which, value = _o.target(kw, "solve", required=False)
    guess = kw.pop("guess", None)
    if which is None and guess is None:
        raise ValueError("solve: nothing to solve for: give delta0, l0, pe or guess")
    every = _o.flag("all", kw.pop("all", False))
    delta0_guess = kw.pop("delta0_guess", None)
    crossings = kw.pop("crossings", None)
    l0_max = kw.pop("l0_max", None)
    if every and which is None:
        raise ValueError("all: lists the balloons of one eyelet tension or length: give pe, delta0 or l0")
    if every and guess is not None:
        raise ValueError("all: scans for every balloon: it takes no guess")
    if delta0_guess is not None:
        if which != "pe":
            raise ValueError("delta0_guess: picks among the balloons of one eyelet tension: it needs pe")
        if every:
            raise ValueError("delta0_guess picks one balloon and all lists every one: give only one of them")
        delta0_guess = _o.number("delta0_guess", delta0_guess, hi=1.0, hi_open=True)
    if crossings is not None:
        if which != "pe":
            raise ValueError("crossings: picks a family among the balloons of one eyelet tension: it needs pe")
        crossings = _o.integer("crossings", crossings, 0, 1000)
    if l0_max is not None:
        if which != "pe" and not every:
            raise ValueError("l0_max: bounds the scan over one eyelet tension, and the families of all=True: "
                             "it needs pe or all")
        l0_max = _o.number("l0_max", l0_max, 0.0, lo_open=True)
    shooting = _o.choice("shooting", kw.pop("shooting", "single"), _SHOOTINGS)
    segments = kw.pop("segments", 0)
    segments = 0 if segments == 0 else _o.integer("segments", segments, 2, 256)
    if cfg["method"] == _o.METHODS["quadrature"] and (shooting or segments):
        raise ValueError(f"{'segments' if segments else 'shooting'}: method 'quadrature' integrates nothing to "
                         "cut into segments; give one or the other")
    spec = {"target_pe": int(which == "pe"), "all": every, "delta0_guess": delta0_guess,
            "crossings": -1 if crossings is None else crossings, "shooting": shooting, "segments": segments,
            "max_growth": _o.number("max_growth", kw.pop("max_growth", 100.0), 0.0, lo_open=True),
            "l0_max": l0_max or 0.0,
            "shape_points": _o.integer("shape_points", kw.pop("shape_points", 201), 2, 1000000),
            "guess": _shot_of(guess, "guess") if guess is not None else None}
    spec["value"] = (_o.l0_of_delta0(cfg["h"], value) if which == "delta0" else value) if which else 0.0
    _o.no_more(kw, "solve")
    found = _balloon.solve(cfg, spec)
    m = _model_of(cfg)
    out = [Solution(_json(text), shape, m, cfg, text) for text, shape in found]
    return out if every else out[0]


def _json(text):
    import json
    return json.loads(text)


def _shot_of(value, name):
    if isinstance(value, Solution):
        return value.shot
    if isinstance(value, (str, os.PathLike)):   # a solve's JSON, as --guess reads it
        return _balloon.read_guess(os.fspath(value))
    if isinstance(value, dict):
        return (float(value["pe"]), float(value["alpha"]), float(value.get("beta", 0.0)), float(value["l0"]))
    try:
        pe, alpha, beta, l0 = (float(v) for v in value)
    except (TypeError, ValueError):
        raise TypeError(f"{name}: a Solution, a solve's dict, or (pe, alpha, beta, l0), got {value!r}") from None
    return (pe, alpha, beta, l0)


def _start_solution(start, model, kw, command):
    """A Solution from start= (a Solution, or solve's keywords), the model's."""
    if isinstance(start, Solution):
        return start
    if isinstance(start, dict):
        acc = {k: kw[k] for k in _o.ACCURACY_KEYS + tuple(_o.MODEL_DEFAULTS) if k in kw}
        return solve(model, **{**acc, **start})
    if isinstance(start, (str, os.PathLike)):   # a solve's JSON: corrected at its l0, as --guess is
        acc = {k: kw[k] for k in _o.ACCURACY_KEYS + tuple(_o.MODEL_DEFAULTS) if k in kw}
        return solve(model, guess=start, **acc)
    raise TypeError(f"{command}: start is a Solution or a dict of solve's keywords, got {type(start).__name__}")


_AXES = {"delta0": 0, "l0": 1, "pe": 2}


def _param_id(name, command, allowed_model=True):
    if not isinstance(name, str):
        raise TypeError(f"param: a name, got {type(name).__name__}")
    q = _balloon.param_of(name.replace("_", "-"))
    if q < 0 or not allowed_model:
        choices = ("delta0", "l0", "pe") if command == "trace" else ()
        choices += ("gamma", "h", "dn", "b", "Lambda", "eyelet_radius")
        raise ValueError(f"param: one of {', '.join(choices)}, got {name!r}")
    return q


def _param_range(model, kw, param, frm, to):
    """A model parameter continued from frm to to: both ends checked as
    that parameter, the model set to frm (the command line's
    cli_common_param_range); its keyword."""
    key = param.replace("-", "_")
    if key == "Lambda" and kw.get("Lambda", model.Lambda if model else "eyelet") == "eyelet":
        raise ValueError("param Lambda: give a numeric Lambda (with Λ = λ_e, Λ is not free)")
    given = {k: kw[k] for k in _o.MODEL_DEFAULTS if k in kw}
    for end, v in (("span[1]", to), ("span[0]", frm)):
        try:
            _o.model_values({**(model.as_dict() if model else _o.MODEL_DEFAULTS), **given, key: v})
        except (ValueError, TypeError) as e:
            raise ValueError(f"{end} = {v:g}: as {param}, {e}") from None
    kw[key] = frm
    return key


def _span(kw, command):
    span = kw.pop("span", None)
    if span is None:
        raise ValueError(f"{command}: span=(from, to) is required")
    try:
        a, b = span
    except (TypeError, ValueError):
        raise TypeError(f"span: a pair (from, to), got {span!r}") from None
    a, b = _o.number("span[0]", a), _o.number("span[1]", b)
    if a == b:
        raise ValueError("span: from and to must differ")
    return a, b


def _trace_object(model, kw):
    """The C half's Trace for trace()/tracing(), and what it traces."""
    param = kw.pop("param", "delta0")
    start = kw.pop("start", None)
    kw_model = dict(kw)
    frm, to = _span(kw, "trace")
    is_model = param not in _AXES
    q = _param_id(param, "trace") if is_model else _balloon.NONE
    if is_model:
        _param_range(model, kw, param, frm, to)
    cfg = _o.config(model, kw, "trace")
    held_which, held = _o.target(kw, "trace", required=False)
    if is_model and held_which is None:
        raise ValueError(f"param {param}: hold exactly one of delta0, l0, pe fixed")
    if not is_model and held_which is not None:
        raise ValueError(f"{held_which}: holds a quantity fixed while a model parameter moves; "
                         f"with param {param!r} use span")
    if param == "delta0" and (frm >= 1.0 or to >= 1.0):
        raise ValueError("span: Δ0 must be < 1")
    if param in ("l0", "pe") and (frm <= 0.0 or to <= 0.0):
        raise ValueError(f"span: {param} must be > 0")
    spec = {"axis": 3 if is_model else _AXES[param], "q": q, "from": frm, "to": to,
            "hold": 1 if held_which == "pe" else 0,
            "held": (_o.l0_of_delta0(cfg["h"], held) if held_which == "delta0" else held) if held_which else 0.0,
            "start": 0, "shot": None, "start_pe": 0.0, "delta0_guess": None}
    if start is not None:
        spec["start"] = 1
        spec["shot"] = _start_solution(start, model, kw_model, "trace").shot
    start_pe = kw.pop("start_pe", None)
    if start_pe is not None:
        if start is not None:
            raise ValueError("start_pe: give start or start_pe, not both")
        spec["start"] = 2
        spec["start_pe"] = _o.number("start_pe", start_pe, 0.0, lo_open=True)
    dg = kw.pop("delta0_guess", None)
    if dg is not None:
        spec["delta0_guess"] = _o.number("delta0_guess", dg, hi=1.0, hi_open=True)
    stability_on = _o.flag("stability", kw.pop("stability", False))
    segments = kw.pop("segments", 0)
    segments = 0 if segments == 0 else _o.integer("segments", segments, 2, 256)
    path_rtol = kw.pop("path_rtol", 0.0)
    path_rtol = 0.0 if path_rtol == 0 else _o.number("path_rtol", path_rtol, 1e-14, 1e-2)
    if 0.0 < path_rtol < cfg["rtol"]:
        raise ValueError(f"path_rtol: the path cannot be followed more tightly than the rows are corrected "
                         f"(rtol {cfg['rtol']:g}), got {path_rtol:g}")
    loose = path_rtol > cfg["rtol"]
    if segments and is_model:
        raise ValueError(f"segments: multiple shooting traces the p_e–Δ0 curve (param delta0, l0 or pe), "
                         f"not param {param!r}")
    if segments and cfg["method"] == _o.METHODS["quadrature"]:
        raise ValueError("segments: method 'quadrature' integrates nothing to cut into segments")
    if segments and loose:
        raise ValueError("segments: a loose path (path_rtol) is single shooting's; give one or the other")
    if stability_on and (segments or loose):
        raise ValueError(f"stability: the spectrum is taken on the rows as traced; not with "
                         f"{'segments' if segments else 'path_rtol'}")
    given = {k: k in kw for k in ("h0", "h_min", "h_max")}
    opts = {"path_rtol": path_rtol,
            "h0": _o.number("h0", kw.pop("h0", 0.05), 0.0, lo_open=True),
            "h_min": _o.number("h_min", kw.pop("h_min", 1e-7), 0.0, lo_open=True),
            "h_max": _o.number("h_max", kw.pop("h_max", 1.0), 0.0, lo_open=True),
            "max_points": _o.integer("max_points", kw.pop("max_points", 2000), 2, 10000000),
            "switch_branches": _o.flag("switch", kw.pop("switch", False)),
            "threads": _o.integer("threads", kw.pop("threads", 0), 0, 64),
            "segments": segments, "stability": stability_on,
            "stability_count": _o.integer("stability_count", kw.pop("stability_count", 12), 2, 400),
            "stability_points": _o.integer("stability_points", kw.pop("stability_points", 32), 8, 400),
            "stability_tol": _o.number("stability_tol", kw.pop("stability_tol", 1e-6), 0.0, 1e-2),
            "stability_points_cap": _o.integer("stability_points_cap", kw.pop("stability_points_cap", 108), 8, 400),
            "criticality": _o.flag("criticality", kw.pop("criticality", True))}
    # the steps not given fit the ones given (libballoon's balloon_trace_fit_steps)
    opts.update({"given_" + k: int(v) for k, v in given.items()})
    _o.no_more(kw, "trace")
    return _balloon.Trace(cfg, spec, opts), bool(stability_on)


def trace(model=None, **kw):
    """A whole curve, as `balloon trace`: param "delta0" | "l0" | "pe" along
    the p_e–Δ0 curve, or a model parameter (gamma, h, dn, b, Lambda,
    eyelet_radius) holding delta0, l0 or pe fixed; span=(from, to); start
    (a Solution, or solve's keywords as a dict; None: the balloon at
    `from`) or start_pe; stability=True for every row's leading spectrum
    and every change of stability located; the trace keywords of the
    command line (h0, h_min, h_max, max_points, switch, threads,
    path_rtol, segments, stability_count, criticality (each located Hopf
    point's first Lyapunov coefficient, in its Special [True]), ...).
    Returns a Branch; the rows' arrays come straight from the C structs."""
    return tracing(model, **kw).run()


class tracing:
    """trace() as an iterator: yields each row (a dict of branch.csv's
    fields) as it is computed; stop when you like (break, or .stop()).
    .branch() is the curve so far (the whole of it after the end)."""

    def __init__(self, model=None, **kw):
        self._t, self._stability = _trace_object(model, kw)
        self._seen = 0
        self._done = False
        self._param = None

    def __iter__(self):
        return self

    def __next__(self):
        while not self._done and self._t.nrows() <= self._seen:
            if not self._t.step():
                self._done = True
        if self._t.nrows() <= self._seen:
            raise StopIteration
        cols = self._t.columns(self._seen)
        if self._param is None:   # (info() builds the stable stretches over every row: once, not per row)
            self._param = self._t.info()["param"]
        rows = Rows(branch_columns(cols, self._param, self._stability))
        row = {k: rows[k][0].item() if hasattr(rows[k][0], "item") else rows[k][0] for k in rows}
        self._seen += 1
        return row

    def stop(self):
        self._done = True

    def run(self):
        while not self._done:
            if not self._t.step():
                self._done = True
        return self.branch()

    def branch(self):
        return Branch(self._t.columns(0), _json(self._t.specials()), self._t.info(), self._stability, self._t)


_SPECTRA = {"leading": 0, "all": 1}


def stability(result=None, model=None, **kw):
    """The spectrum of a steady balloon's small motions, as `balloon
    stability`: result a Solution (or solve's keywords as a dict, or None
    with them given here: delta0=..., pe=..., ...); count [20], points
    [32], tol [1e-6], points_cap [108], spectrum "leading" | "all",
    window (ε: also every resolved mode with Re σ > −ε), modes=True for
    the mode shapes.  Returns a Spectrum: the JSON's fields, .sigma (a
    complex array), .errors, .kinds, .nodes, .modes."""
    opts = {"count": _o.integer("count", kw.pop("count", 20), 1, 1000),
            "points": _o.integer("points", kw.pop("points", 32), 8, 400),
            "tol": _o.number("tol", kw.pop("tol", 1e-6), 0.0, 1e-2),
            "points_cap": _o.integer("points_cap", kw.pop("points_cap", 108), 8, 400),
            "method": _o.choice("spectrum", kw.pop("spectrum", "leading"), _SPECTRA),
            "shapes": _o.flag("modes", kw.pop("modes", False)), "window": None}
    w = kw.pop("window", None)
    if w is not None:
        opts["window"] = _o.number("window", w, 0.0)
    sol = _solution_for(result, model, kw, "stability")
    text, modes = _balloon.stability(sol._cfg, sol.shot, opts)
    return Spectrum(_json(text), modes)


def _solution_for(result, model, kw, command):
    """The balloon a stability or a simulation starts from, and its cfg."""
    if result is None:
        which = [k for k in ("delta0", "l0", "pe", "guess") if kw.get(k) is not None]
        if not which:
            raise ValueError(f"{command}: give a Solution, or delta0, l0, pe or guess")
        solve_kw = {k: kw.pop(k) for k in ("delta0", "l0", "pe", "delta0_guess", "guess") if k in kw}
        solve_kw.update({k: kw.pop(k) for k in _o.ACCURACY_KEYS + tuple(_o.MODEL_DEFAULTS) if k in kw})
        _o.no_more(kw, command)
        return solve(model, **solve_kw)
    sol = _start_solution(result, model, kw, command)
    for k in _o.ACCURACY_KEYS + tuple(_o.MODEL_DEFAULTS):
        kw.pop(k, None)
    _o.no_more(kw, command)
    return sol


_SOLVERS = {"klu": 0, "dense": 1}


def _ramp(value):
    if value is None:
        return None
    if isinstance(value, str):
        parts = value.split(":")
        if len(parts) != 4:
            raise ValueError(f"ramp: NAME:FROM:TO:TURNS (NAME h or l0), got {value!r}")
        value = (parts[0], float(parts[1]), float(parts[2]), float(parts[3]))
    try:
        name, frm, to, turns = value
    except (TypeError, ValueError):
        raise TypeError(f"ramp: (name, from, to, turns), got {value!r}") from None
    if name not in ("h", "l0"):
        raise ValueError(f"ramp: name is 'h' (the fixed eyelet's height) or 'l0' (the string's length), got {name!r}")
    return (name, _o.number("ramp from", frm, 0.0, lo_open=True), _o.number("ramp to", to, 0.0, lo_open=True),
            _o.number("ramp turns", turns, 0.0, lo_open=True))


def simulate(result=None, model=None, **kw):
    """A steady balloon set in motion, as `balloon simulate`: result a
    Solution (or solve's keywords as a dict, or None with them given
    here); turns [10], disturb (the amplitude A along the leading mode),
    disturb_mode (the K-th lowest instead), disturb_shape (a dict of
    arrays s and any of dx, dy, dz, vx, vy, vz), ramp ("h" or "l0", from,
    to, turns), nodes [200], samples [16 a turn], snapshots [every
    `samples` rows], motion_rtol [1e-6], motion_atol, solver "klu" |
    "dense", history, events [True].  Returns a Motion."""
    turns = _o.number("turns", kw.pop("turns", 10.0), 0.0, 1e6, lo_open=True)
    amplitude = _o.number("disturb", kw.pop("disturb", 0.0))
    mode = kw.pop("disturb_mode", None)
    shape = kw.pop("disturb_shape", None)
    if (shape is not None or mode is not None) and amplitude == 0.0:
        raise ValueError(f"{'disturb_shape' if shape is not None else 'disturb_mode'}: give the amplitude, disturb=A")
    if shape is not None and mode is not None:
        raise ValueError("disturb_shape and disturb_mode: one disturbance, not both")
    nodes = _o.integer("nodes", kw.pop("nodes", 200), 4, 100000)
    samples = _o.integer("samples", kw.pop("samples", 16), 1, 100000)
    snapshots = _o.integer("snapshots", kw.pop("snapshots", samples), 1, 100000000)
    rtol = _o.number("motion_rtol", kw.pop("motion_rtol", 1e-6), 0.0, 1.0, lo_open=True, hi_open=True)
    atol = _o.number("motion_atol", kw.pop("motion_atol", rtol), 0.0, lo_open=True)
    ramp = _ramp(kw.pop("ramp", None))
    if turns * samples > 1e7:
        raise ValueError(f"turns × samples: at most 1e7 rows, got {turns * samples:.3g}")
    rows = math.ceil(turns * samples)
    if 8.0 * 8.0 * (rows // snapshots + 2) * (nodes + 1) > 2e9:
        raise ValueError("snapshots: the snapshots would take more than 2 GB: fewer (raise snapshots) or fewer nodes")
    opts = {"nodes": nodes, "motion_rtol": rtol, "motion_atol": atol,
            "solver": _o.choice("solver", kw.pop("solver", "klu"), _SOLVERS),
            "history": _o.flag("history", kw.pop("history", False)),
            "events": _o.flag("events", kw.pop("events", True)), "ramp_h": 0, "ramp_l0": 0, "h_to": 0.0,
            "l0_to": 0.0, "ramp_time": 0.0, "turns": turns, "disturb": amplitude, "samples": samples,
            "snapshots": snapshots, "disturb_mode": -1 if mode is None else _o.integer("disturb_mode", mode, 0, 7)}
    if ramp:
        name, frm, to, rturns = ramp
        opts["ramp_time"] = 2.0 * math.pi * rturns
        opts["ramp_h" if name == "h" else "ramp_l0"] = 1
        opts["h_to" if name == "h" else "l0_to"] = to
        if name == "h":
            kw["h"] = frm
        elif result is None and not any(kw.get(k) is not None for k in ("delta0", "l0", "pe", "guess")):
            kw["l0"] = frm
    if isinstance(shape, (str, os.PathLike)):   # the --disturb-shape CSV, by libballoon's reader
        shape = _balloon.shape_file(os.fspath(shape))
    if shape is not None:
        if not isinstance(shape, dict) or "s" not in shape:
            raise TypeError("disturb_shape: a dict of arrays with 's' and any of dx, dy, dz, vx, vy, vz")
        unknown = set(shape) - {"s", "dx", "dy", "dz", "vx", "vy", "vz"}
        if unknown:
            raise ValueError(f"disturb_shape: unknown column {sorted(unknown)[0]!r}")
        opts["shape_s"] = shape["s"]
        for c in ("dx", "dy", "dz", "vx", "vy", "vz"):
            opts[c] = shape.get(c)
    sol = _solution_for(result, model, kw, "simulate")
    if ramp and ramp[0] == "h" and sol.model.h != ramp[1]:
        raise ValueError(f"ramp: h starts at {ramp[1]:g}, but the balloon given has h = {sol.model.h:g}")
    if ramp and ramp[0] == "l0" and not abs(sol.l0 - ramp[1]) <= 1e-9 * ramp[1]:
        raise ValueError(f"ramp: l0 starts at {ramp[1]:.10g}; the balloon found has l0 = {sol.l0:.10g}")
    import time
    t0 = time.perf_counter()
    sim = _balloon.Simulation(sol._cfg, sol.shot, opts)
    raw = sim.run()
    dist = {"amplitude": amplitude} if amplitude else {}
    if amplitude and shape is None:
        dist.update({"mode_re": raw["mode_re"], "mode_im": raw["mode_im"]})
        if mode is not None:
            dist["mode"] = mode
    return Motion(raw, sol, dist, sim, time.perf_counter() - t0, bool(opts["events"]))


_FOLDS = {"pe": 0, "delta0": 1}


def folds(model=None, **kw):
    """A fold of the p_e–Δ0 curve followed in a second parameter, as
    `balloon folds`: fold "pe" | "delta0", param (gamma, h, dn, b, Lambda,
    eyelet_radius), span=(from, to); the first fold up from the straight
    string at start_delta0 [−0.7], or nearest start (a Solution) or the
    balloon of tension start_pe (nearest delta0_guess), or a fold a trace
    found: from_special=PATH (its special.json) and index=K (the entry),
    the trace's model there (its run.json) under the keywords given, the
    fold's kind, and span=(None, to) from the fold's own value of param;
    max_steps [400].  Returns a FoldCurve.  With a Hopf or Krein entry, or
    start (a balloon) and mode_index=K (its mode K, as stability lists
    them), the stability boundary: a BoundaryCurve."""
    from_special, index = kw.pop("from_special", None), kw.pop("index", None)
    special = None
    if (from_special is None) != (index is None):
        raise ValueError("folds: from_special=PATH and index=K (which of its entries) go together")
    if from_special is not None:
        if "start" in kw or "start_pe" in kw:
            raise ValueError("folds: give only one of start, start_pe and from_special")
        shot, kind, settings, omega = _balloon.read_fold(os.fspath(from_special),
                                                         _o.integer("index", index, 0, 1000000))
        special = {"shot": shot, "omega": omega}
        kw.setdefault("fold", kind)
        for name, value in settings:
            key = name.replace("-", "_")
            try:
                special[key] = float(value)
            except ValueError:
                special[key] = value   # Lambda = "eyelet"
            kw.setdefault(key, special[key])
        span = kw.get("span")
        param_key = (kw.get("param") or "").replace("-", "_")
        if isinstance(span, (tuple, list)) and len(span) == 2 and span[0] is None and param_key in special:
            kw["span"] = (special[param_key], span[1])
    mode_index = kw.pop("mode_index", None)
    if mode_index is not None:   # a balloon's mode: its stability boundary (folds --guess FILE --mode-index K)
        if special is not None or "fold" in kw:
            raise ValueError("folds: mode_index=K goes with start= (a balloon), not with from_special or fold")
        start = kw.pop("start", None)
        if start is None:
            raise ValueError("folds: mode_index=K needs start= (the balloon whose mode K is followed)")
        probe = {k: v for k, v in kw.items() if k not in ("param", "span", "max_steps", "max_step")}
        sol = _start_solution(start, model, dict(probe), "folds")
        omega, krein = _balloon.spec_from_mode(_o.config(model, probe, "folds"), sol.shot,
                                               _o.integer("mode_index", mode_index, 0, 11))
        kw["fold"] = "krein" if krein else "hopf"
        special = {"shot": sol.shot, "omega": omega}
    if kw.get("fold") in ("hopf", "krein"):
        return _boundary(model, special, kw)
    fold = _o.choice("fold", kw.pop("fold", None) or "", _FOLDS) if "fold" in kw else None
    if fold is None:
        raise ValueError("folds: fold='pe' or fold='delta0' is required")
    param, q, frm, to = _continued(model, kw, "folds")
    start = kw.pop("start", None)
    start_pe = kw.pop("start_pe", None)
    dg = kw.pop("delta0_guess", None)
    spec = {"fold": fold, "q": q, "from": frm, "to": to, "start": 0,
            "start_delta0": _o.number("start_delta0", kw.pop("start_delta0", -0.7), hi=1.0, hi_open=True),
            "start_pe": 0.0, "delta0_guess": None, "shot": None,
            "max_steps": _o.integer("max_steps", kw.pop("max_steps", 400), 1, 1000000)}
    kw_model = dict(kw)
    cfg = _o.config(model, kw, "folds")
    if start is not None and start_pe is not None:
        raise ValueError("start and start_pe: give one of them")
    if start is not None:
        spec["start"] = 1
        spec["shot"] = _start_solution(start, model, kw_model, "folds").shot
    if start_pe is not None:
        spec["start"] = 2
        spec["start_pe"] = _o.number("start_pe", start_pe, 0.0, lo_open=True)
    if dg is not None:
        if start_pe is None:
            raise ValueError("delta0_guess: picks the balloon of start_pe: it needs start_pe")
        spec["delta0_guess"] = _o.number("delta0_guess", dg, hi=1.0, hi_open=True)
    if special is not None:   # the fold's own balloon: the fold nearest it is itself
        spec["start"] = 1
        spec["shot"] = special["shot"]
    _o.no_more(kw, "folds")
    rows, end, _status = _balloon.folds(cfg, spec)
    return FoldCurve(rows, end, param)


def _continued(model, kw, who):
    """A continuation's second parameter from the keywords: its name, its
    id, its range (span), the model set to start there (the drag system
    when it is dn)."""
    param = kw.pop("param", None)
    if param is None:
        raise ValueError(f"{who}: param is required")
    q = _param_id(param, who)
    frm, to = _span(kw, who)
    if _param_range(model, kw, param, frm, to) == "dn":
        kw["kind"] = "drag"
    return param, q, frm, to


def _boundary(model, special, kw):
    """folds() of a Hopf point or a Krein collision (from_special's entry,
    or fold="hopf" | "krein" with it): its stability boundary, as `balloon
    folds --from-special` with such an entry; max_steps [400], max_step
    [0.1].  Returns a BoundaryCurve."""
    kind = kw.pop("fold")
    if special is None:
        raise ValueError(f"folds: fold='{kind}' follows a stability change of a trace: from_special=PATH and index=K")
    param, q, frm, to = _continued(model, kw, "folds")
    spec = {"q": q, "from": frm, "to": to, "shot": special["shot"], "omega": special["omega"], "krein": int(kind == "krein"),
            "max_steps": _o.integer("max_steps", kw.pop("max_steps", 400), 1, 1000000),
            "max_step": _o.number("max_step", kw.pop("max_step", 0.1), 1e-4, 1.0)}
    cfg = _o.config(model, kw, "folds")
    _o.no_more(kw, "folds")
    rows, end, _status, why, points = _balloon.boundary(cfg, spec)
    return BoundaryCurve(rows, end, param, why, points)


def map(model=None, **kw):
    """Every fold and Hopf point of a seed curve followed in a second
    parameter, as `balloon folds --map`: param (gamma, h, dn, b, Lambda,
    eyelet_radius), span=(from, to), seed [from] (the seed curve's value
    of param, followed both ways when inside), seed_span=(d0, d1) (the
    seed's delta0 range [(-0.8, 0.45)]), max_steps [400], max_step [0.1],
    samples [5] (the sample curves that label the plane's regions), and
    the model's keywords.  Returns a MapResult."""
    seed, (d0, d1) = kw.pop("seed", None), kw.pop("seed_span", (-0.8, 0.45))
    param, q, frm, to = _continued(model, kw, "map")
    seed = _o.number("seed", frm if seed is None else seed)
    spec = {"q": q, "from": frm, "to": to, "seed": seed,
            "delta0_from": _o.number("seed_span", d0, hi=1.0, hi_open=True),
            "delta0_to": _o.number("seed_span", d1, hi=1.0, hi_open=True),
            "max_steps": _o.integer("max_steps", kw.pop("max_steps", 400), 1, 1000000),
            "max_step": _o.number("max_step", kw.pop("max_step", 0.1), 1e-4, 1.0),
            "samples": _o.integer("samples", kw.pop("samples", 5), 0, 64)}
    cfg = _o.config(model, kw, "map")
    _o.no_more(kw, "map")
    rows, run, labels = _balloon.map(cfg, spec, param)
    return MapResult(rows, run, param, labels)


# ---- scenes (docs/batch.md): a scene file's curves run here ----------------------

_SCENE_NUMBERS = {"gamma", "h", "dn", "b", "eyelet-radius", "rtol", "atol", "from", "to", "delta0", "l0", "pe", "seed",
                  "seed-from", "seed-to", "max-step",
                  "delta0-guess", "start-pe", "h0", "h-min", "h-max", "start-delta0", "l0-max", "turns", "disturb",
                  "motion-rtol", "motion-atol"}
_SCENE_INTEGERS = {"max-points", "stability-points-cap", "steps", "shape-points", "crossings", "nodes", "samples", "snapshots",
                   "quadrature-nodes"}
_SCENE_FLAGS = {"switch", "history", "animate"}
_SCENE_RENAMED = {"model": "kind", "steps": "max_steps"}


def _scene_keywords(keys):
    """A scene's keys (already checked by libballoon's reader) as keywords."""
    kw = {}
    for key, value, _line in keys:
        if key in _SCENE_FLAGS:
            if key != "animate":         # a picture: the command line's, not the module's
                kw[key] = value not in ("false", "0")
            continue
        if key == "Lambda":
            v = value if value == "eyelet" else float(value)
        elif key in _SCENE_NUMBERS:
            v = float(value)
        elif key in _SCENE_INTEGERS:
            v = int(value)
        else:
            v = value
        kw[_SCENE_RENAMED.get(key, key.replace("-", "_"))] = v
    if "from" in kw or "to" in kw:
        kw["span"] = (kw.pop("from"), kw.pop("to"))
    if "seed_from" in kw or "seed_to" in kw:
        kw["seed_span"] = (kw.pop("seed_from", -0.8), kw.pop("seed_to", 0.45))
    return kw


class Scene:
    """A scene run from Python: .results (each curve's name to what its
    command returns: a Branch, a FoldCurve, a Solution or a Motion, in
    the file's order), .labels, and the scene's .name, .title, .kind,
    .x and .y (the columns its picture plots)."""

    def __init__(self, info, results):
        self.name, self.title, self.kind = info["name"], info["title"], info["kind"]
        self.x, self.y, self.path = info["x"], info["y"], info["path"]
        self.results = results
        self.labels = {c["name"]: c["label"] for c in info["curves"]}

    def __getitem__(self, curve):
        return self.results[curve]

    def __repr__(self):
        return f"Scene({self.name!r}, {self.kind}, curves: {', '.join(self.results)})"


def run_scene(path, curves=None):
    """Run a scene file's curves (data/scenes/; docs/batch.md) as `balloon
    batch` runs them, one after the other here: a trace scene's by
    trace() (with stability when the scene says so), folds by folds(),
    shapes by solve(), simulate by simulate().  curves: the names to run
    [every one].  The file is read by libballoon's reader, with its
    checks: a bad scene raises InvalidError naming its file and line."""
    info = _balloon.scene(str(path))
    run = {"trace": trace, "folds": folds, "shapes": solve, "simulate": simulate, "map": map}[info["kind"]]
    names = [c["name"] for c in info["curves"]]
    for c in curves or ():
        if c not in names:
            raise ValueError(f"curves: no [curve {c}] in {path} (its curves: {', '.join(names)})")
    results = {}
    for c in info["curves"]:
        if curves is not None and c["name"] not in curves:
            continue
        kw = _scene_keywords(info["common"] + c["keys"])
        if info["kind"] == "trace" and info["stability"]:
            kw["stability"] = True
        results[c["name"]] = run(**kw)
    return Scene(info, results)
