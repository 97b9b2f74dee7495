"""_options.py — keywords to the C half's dicts, with the command line's
names, defaults and checks (docs/guide.md): a bad value raises
ValueError or TypeError naming the keyword."""

import math
import numbers

from . import _errors

# the model (balloon_model_default) and the accuracy (the command line's)
MODEL_DEFAULTS = {"gamma": 33.0, "h": 10.0, "dn": 0.0, "b": 0.0, "Lambda": "eyelet",
                  "eyelet_radius": 1.0, "kind": "auto"}
ACCURACY_PRESETS = {"fast": 1e-5, "default": 1e-8, "high": 1e-10, "max": 1e-12}
KINDS = {"auto": 0, "planar": 1, "drag": 2}
METHODS = {"variational": 0, "cvodes": 1, "quadrature": 2, "auto": 3}
INTEGRATORS = {"adams": 0, "bdf": 1}
CLOCKS = {"s": 0, "tension": 1}
ACCURACY_KEYS = ("accuracy", "rtol", "atol", "method", "integrator", "clock", "quadrature_nodes")


def number(name, value, lo=-math.inf, hi=math.inf, lo_open=False, hi_open=False):
    """A finite real in its range, or ValueError/TypeError naming it."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: a number, got {type(value).__name__} {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be a finite number, got {value!r}")
    if v < lo or v > hi or (lo_open and v == lo) or (hi_open and v == hi):
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        raise ValueError(f"{name}: must lie in {left}{lo:g}, {hi:g}{right}, got {value!r}")
    return v


def integer(name, value, lo, hi):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: an integer, got {type(value).__name__} {value!r}")
    v = int(value)
    if v < lo or v > hi:
        raise ValueError(f"{name}: must lie in {lo}..{hi}, got {value!r}")
    return v


def choice(name, value, choices):
    if not isinstance(value, str):
        raise TypeError(f"{name}: one of {', '.join(choices)}, got {type(value).__name__} {value!r}")
    if value not in choices:
        raise ValueError(f"{name}: one of {', '.join(choices)}, got {value!r}")
    return choices[value]


def flag(name, value):
    if not isinstance(value, (bool, numbers.Integral)):
        raise TypeError(f"{name}: True or False, got {type(value).__name__} {value!r}")
    return int(bool(value))


def model_values(values):
    """Checked model keywords (gamma, h, dn, b, Lambda, eyelet_radius, kind)."""
    out = {}
    for key in ("gamma", "h"):
        out[key] = number(key, values[key], 0.0, lo_open=True)
    for key in ("dn", "b", "eyelet_radius"):
        out[key] = number(key, values[key], 0.0)
    lam = values["Lambda"]
    if isinstance(lam, str):
        if lam != "eyelet":
            raise ValueError(f"Lambda: 'eyelet' or a number >= 1, got {lam!r}")
        out["Lambda"] = "eyelet"
    else:
        out["Lambda"] = number("Lambda", lam, 1.0)
    choice("kind", values["kind"], KINDS)
    out["kind"] = values["kind"]
    return out


def config(model, kw, command):
    """The C half's cfg: the model's fields (overridden by model keywords in
    kw) and the accuracy keywords, taken out of kw."""
    values = dict(model.as_dict()) if model is not None else dict(MODEL_DEFAULTS)
    for key in MODEL_DEFAULTS:
        if key in kw:
            values[key] = kw.pop(key)
    m = model_values(values)
    acc = {k: kw.pop(k) for k in ACCURACY_KEYS if k in kw}
    rtol = 1e-8
    if "accuracy" in acc:
        rtol = ACCURACY_PRESETS[_choice_name("accuracy", acc["accuracy"], ACCURACY_PRESETS)]
    if "rtol" in acc:
        rtol = number("rtol", acc["rtol"], 1e-14, 1e-2)
    atol = number("atol", acc["atol"], 0.0, 1e-2, lo_open=True) if "atol" in acc else 1e-2 * rtol
    method = choice("method", acc.get("method", "auto"), METHODS)
    planar = m["kind"] == "planar" or (m["kind"] == "auto" and m["dn"] == 0.0)
    if method == METHODS["quadrature"] and not planar:
        raise ValueError(f"method: 'quadrature' is for drag-free models only (dn = 0), got dn = {m['dn']:g}; "
                         "with drag shoot (method='variational')")
    nodes = acc.get("quadrature_nodes", 0)
    nodes = 0 if nodes == 0 else integer("quadrature_nodes", nodes, 2, 128)
    cfg = {"gamma": m["gamma"], "h": m["h"], "dn": m["dn"], "b": m["b"],
           "Lambda": None if m["Lambda"] == "eyelet" else m["Lambda"], "eyelet_radius": m["eyelet_radius"],
           "kind": KINDS[m["kind"]], "rtol": rtol, "atol": atol, "method": method,
           "integrator": choice("integrator", acc.get("integrator", "adams"), INTEGRATORS),
           "clock": choice("clock", acc.get("clock", "tension"), CLOCKS), "quadrature_nodes": nodes}
    return cfg


def _choice_name(name, value, choices):
    choice(name, value, {k: k for k in choices})
    return value


def no_more(kw, command):
    """Keywords left over are misspelt: TypeError naming them (and the nearest)."""
    if not kw:
        return
    import difflib
    bad = sorted(kw)[0]
    near = difflib.get_close_matches(bad, _KNOWN.get(command, ()), n=1)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    raise TypeError(f"{command}() got an unexpected keyword argument {bad!r}{hint}")


_COMMON = tuple(MODEL_DEFAULTS) + ACCURACY_KEYS
_KNOWN = {
    "solve": _COMMON + ("pe", "l0", "delta0", "delta0_guess", "all", "guess", "crossings", "l0_max", "shooting",
                        "segments", "max_growth", "shape_points"),
    "trace": _COMMON + ("param", "span", "start", "stability", "delta0", "l0", "pe", "delta0_guess", "start_pe",
                        "switch", "segments", "path_rtol", "threads", "stability_count", "stability_points",
                        "stability_tol", "stability_points_cap", "max_points", "h0", "h_min", "h_max"),
    "stability": _COMMON + ("count", "points", "tol", "points_cap", "spectrum", "window", "modes"),
    "simulate": _COMMON + ("turns", "disturb", "disturb_mode", "disturb_shape", "ramp", "nodes", "samples",
                           "snapshots", "motion_rtol", "motion_atol", "solver", "history", "events"),
    "folds": _COMMON + ("param", "span", "fold", "start", "start_delta0", "start_pe", "delta0_guess", "max_steps"),
}


def target(kw, command, required=True):
    """Which balloon: exactly one of delta0, l0, pe (delta0_guess with pe)."""
    given = [k for k in ("delta0", "l0", "pe") if kw.get(k) is not None]
    if len(given) > 1:
        raise ValueError(f"{command}: give only one of delta0, l0 and pe")
    if not given:
        if required:
            raise ValueError(f"{command}: nothing to solve for: give delta0, l0 or pe")
        return None, None
    k = given[0]
    v = kw.pop(k)
    for other in ("delta0", "l0", "pe"):
        kw.pop(other, None)
    if k == "delta0":
        v = number("delta0", v, hi=1.0, hi_open=True)
    else:
        v = number(k, v, 0.0, lo_open=True)
    return k, v


def l0_of_delta0(h, delta0):
    """l0 = h/(1 − Δ0)."""
    return h / (1.0 - delta0)
