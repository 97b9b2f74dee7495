"""_options.py — keywords to the C half's dicts, with the command line's
names, defaults and checks: the model and the accuracy by libballoon's
own rules (balloon/settings.h), the rest here; a bad value raises
ValueError or TypeError naming the keyword."""

import math
import numbers
import re

from . import _balloon, _errors

# the model (balloon_model_default) and the accuracy (the command line's)
MODEL_DEFAULTS = {"gamma": 33.0, "h": 10.0, "dn": 0.0, "b": 0.0, "Lambda": "eyelet",
                  "eyelet_radius": 1.0, "kind": "auto"}
KINDS = {"auto": 0, "planar": 1, "drag": 2}
METHODS = {"variational": 0, "cvodes": 1, "quadrature": 2, "auto": 3}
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


# keyword → the library's setting (settings.h names the options as the command line does)
_SETTING = {"kind": "model", "eyelet_radius": "eyelet-radius", "quadrature_nodes": "quadrature-nodes"}
_NUMERIC = {"gamma", "h", "dn", "b", "eyelet_radius", "rtol", "atol"}
_NAMES = {"kind", "accuracy", "method", "integrator", "clock"}


def python_words(message):
    """The library's message in the module's words: --eyelet-radius is
    eyelet_radius, --model is kind."""
    return re.sub(r"--([A-Za-z][A-Za-z-]*)",
                  lambda m: {"model": "kind"}.get(m.group(1), m.group(1).replace("-", "_")), message)


def _text(name, value):
    """A keyword's value as the text the library reads (types checked here)."""
    if name == "Lambda" and isinstance(value, str):
        return value
    if name in _NAMES:
        if not isinstance(value, str):
            raise TypeError(f"{name}: a name, got {type(value).__name__} {value!r}")
        return value
    if name == "quadrature_nodes":
        return str(integer(name, value, -2**62, 2**62))
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: a number, got {type(value).__name__} {value!r}")
    return str(int(value)) if isinstance(value, numbers.Integral) else repr(float(value))


def settings(values):
    """The C half's cfg from model and accuracy keywords, by libballoon's
    rules (balloon_settings): InvalidError (a ValueError) in the module's
    words for a value it refuses."""
    pairs = [(_SETTING.get(k, k), _text(k, v)) for k, v in values.items()]
    try:
        return _balloon.settings(pairs)
    except _errors.InvalidError as e:
        raise _errors.InvalidError(python_words(str(e)), e.status, e.info) from None


def model_values(values):
    """Checked model keywords (gamma, h, dn, b, Lambda, eyelet_radius, kind)."""
    cfg = settings({k: values[k] for k in MODEL_DEFAULTS})
    out = {k: cfg[k] for k in ("gamma", "h", "dn", "b", "eyelet_radius")}
    out["Lambda"] = "eyelet" if cfg["Lambda"] is None else cfg["Lambda"]
    out["kind"] = values["kind"]
    return out


def config(model, kw, command):
    """The C half's cfg: the model's fields (overridden by model keywords in
    kw) and the accuracy keywords, taken out of kw."""
    values = dict(model.as_dict()) if model is not None else dict(MODEL_DEFAULTS)
    for key in MODEL_DEFAULTS:
        if key in kw:
            values[key] = kw.pop(key)
    for key in ACCURACY_KEYS:
        if key in kw:
            values[key] = kw.pop(key)
    return settings(values)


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
                        "stability_tol", "stability_points_cap", "criticality", "max_points", "h0", "h_min", "h_max"),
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
