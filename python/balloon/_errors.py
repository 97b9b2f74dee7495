"""_errors.py — one exception for every library status (balloon/status.h,
cont/system.h), raised by the C half through `_factory`."""

class BalloonError(Exception):
    """A libballoon failure: .status (the library's code), .info (what was
    reached: residual, newton_iterations, pe, l0, ... where known)."""

    def __init__(self, message, status=None, info=None):
        super().__init__(message)
        self.status = status
        self.info = dict(info or {})

    def __getattr__(self, name):
        info = self.__dict__.get("info", {})
        if name in info:
            return info[name]
        raise AttributeError(name)


class InvalidError(BalloonError, ValueError):
    """BALLOON_EINVAL / CONT_EINVAL: a parameter or option out of its domain."""


class BalloonMemoryError(BalloonError, MemoryError):
    """BALLOON_ENOMEM / CONT_ENOMEM."""


class SlackError(BalloonError):
    """BALLOON_ESLACK: the tension vanished, the string went slack."""


class IntegrationError(BalloonError):
    """BALLOON_EINTEGRATE: the integrator (CVODES) failed on a shot."""


class ConvergenceError(BalloonError):
    """BALLOON_ENOCONV / CONT_ENOCONV: Newton did not converge; .residual
    is the residual it stopped at (NaN where the shot was not finite)."""

    @property
    def residual(self):
        return self.info.get("residual", float("nan"))


class FoldError(ConvergenceError):
    """BALLOON_EFOLD: stepping toward a target met a fold it cannot pass."""


class UnboundedError(BalloonError):
    """BALLOON_EUNBOUNDED: the branch runs off to unbounded tension."""


class NotFoundError(BalloonError):
    """BALLOON_ENOTFOUND: a search found no balloon."""


class ImpossibleError(NotFoundError):
    """BALLOON_EIMPOSSIBLE: the model allows no balloon here (p_e below its least value)."""


class TooManyCrossingsError(NotFoundError):
    """BALLOON_ETOOMANY: the balloon would cross the axis more often than a search follows."""


class BalloonIOError(BalloonError, OSError):
    """BALLOON_EIO: a file could not be read or written."""


class InterruptedSearch(BalloonError):
    """BALLOON_EINTERRUPTED: a long search was asked to stop (Ctrl-C
    raises KeyboardInterrupt itself; this is the status without it)."""


class FunctionError(BalloonError):
    """CONT_EFUNC: the problem's residual failed at a requested point."""


# the codes of balloon/status.h and cont/system.h
_BY_STATUS = {
    1: FunctionError, 2: ConvergenceError, 3: BalloonMemoryError, 4: InvalidError,
    100: InvalidError, 101: BalloonMemoryError, 102: SlackError, 103: IntegrationError,
    104: ConvergenceError, 105: FoldError, 106: UnboundedError, 107: NotFoundError,
    108: BalloonIOError, 109: ImpossibleError, 110: TooManyCrossingsError, 111: InterruptedSearch,
}


def exception_for(status):
    """The exception class of a library status."""
    return _BY_STATUS.get(status, BalloonError)


def _factory(status, message, info):
    """Called by the C half: the exception instance for status."""
    cls = exception_for(status)
    return cls(_explain(cls, message, info), status, info)


def _explain(cls, message, info):
    # the command line's wording, where the info says more than the status
    if cls is ConvergenceError and "residual" in info and "newton_iterations" in info:
        r = info["residual"]
        if r != r:
            return (f"no convergence: the residual is not a finite number at the start "
                    f"(p_e = {info.get('pe', float('nan')):.6g}, l0 = {info.get('l0', float('nan')):.6g})")
        return (f"no convergence: Newton's method stopped with residual {r:.3e} "
                f"after {info['newton_iterations']} iterations")
    if cls is ConvergenceError and "row" in info:
        return f"no convergence: row {info['row']} could not be corrected (residual {info['residual']:.3e})"
    return message
