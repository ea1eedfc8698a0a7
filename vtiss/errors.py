"""Exception types raised by vtiss for bad input and failed runs."""


class VtissError(Exception):
    """Base class: the CLI prints these as one-line errors and exits with status 2."""


class ParameterError(VtissError, ValueError):
    """A parameter is missing, unknown, or outside its allowed range."""


class SimulationError(VtissError, RuntimeError):
    """A run diverged or produced non-finite values; the message says when and where."""


def require_positive(name: str, value, unit: str) -> float:
    """``value`` as a float if finite and > 0; else a ParameterError naming it, its value and unit."""
    import math

    value = float(value)
    if not math.isfinite(value) or value <= 0:
        raise ParameterError(f"{name} = {value!r} {unit}: must be > 0")
    return value
