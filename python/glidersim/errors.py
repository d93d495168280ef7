"""The exceptions glidersim raises.

Every error of the library is a :class:`Error`. The subclasses carry what the message says as
attributes, so a notebook can act on them without parsing text::

    try:
        glidersim.load("my_glider.json")
    except glidersim.InputError as e:
        print(e.file, e.field, e.reason)
"""

from __future__ import annotations

from typing import Optional

__all__ = [
    "Error",
    "InputError",
    "ParameterError",
    "FlightError",
    "WriteError",
    "NoFeasibleDesign",
    "SearchInterrupted",
    "InputWarning",
]


class Error(Exception):
    """Base class of every glidersim error (a request that breaks a rule or cannot be done)."""


class InputError(Error, ValueError):
    """A glider file (or dict) that cannot be read: missing, not JSON, a field of the wrong
    type or out of its domain.

    Attributes:
        file: the file as given (``"<dict>"`` for a dict).
        field: the JSON path of the field (``"."`` for the document root), or None when the
            file could not be read at all.
        reason: why, as a sentence fragment.
    """

    def __init__(
        self,
        message: str,
        *,
        file: Optional[str] = None,
        field: Optional[str] = None,
        reason: str = "",
    ) -> None:
        super().__init__(message)
        self.file = file
        self.field = field
        self.reason = reason


class ParameterError(Error, ValueError):
    """A keyword argument outside its allowed range or set.

    Attributes:
        parameter: the keyword argument's name (``"energy"``, ``"rtol"``, ...).
        quantity: the physical quantity with its unit (``"launch energy [ft-lbf]"``).
        value: the value as given, as text.
        allowed: what is allowed (``"must be positive"``).
    """

    def __init__(
        self,
        message: str,
        *,
        parameter: str = "",
        quantity: str = "",
        value: str = "",
        allowed: str = "",
    ) -> None:
        super().__init__(message)
        self.parameter = parameter
        self.quantity = quantity
        self.value = value
        self.allowed = allowed


class FlightError(Error):
    """A flight that could not be finished: it diverged, did not land within its time limit,
    or the integrator gave up.

    Attributes:
        file: the glider's file, when the library names it.
        flight: which flight (``"competition flight at 8 ft-lbf"``), when named.
        reason: why.
    """

    def __init__(
        self,
        message: str,
        *,
        file: Optional[str] = None,
        flight: Optional[str] = None,
        reason: str = "",
    ) -> None:
        super().__init__(message)
        self.file = file
        self.flight = flight
        self.reason = reason


class WriteError(Error, OSError):
    """An output file that cannot be written (its folder is missing or read-only, it is a
    folder or a link, or it is one of the inputs).

    Attributes:
        file: the output file.
        reason: why.
        output: the keyword argument of that output (``"mcap"``, ``"rrd"``, ``"output"``),
            when the library names it.
    """

    def __init__(
        self,
        message: str,
        *,
        file: Optional[str] = None,
        reason: str = "",
        output: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.file = file
        self.reason = reason
        self.output = output

    def __str__(self) -> str:
        # OSError's own __str__ would show the constructor's arguments instead.
        return str(self.args[0]) if self.args else ""


class NoFeasibleDesign(Error):
    """An optimization in which no candidate met every rule and stability constraint, so it
    has no optimum.

    Attributes:
        evaluations: candidates evaluated.
        blocked: (constraint, number of candidates it blocked) pairs.
    """

    def __init__(self, message: str, *, evaluations: int = 0, blocked=()) -> None:
        super().__init__(message)
        self.evaluations = evaluations
        self.blocked = list(blocked)


class SearchInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`glidersim.optimize`: the search stopped after its current
    generation. A KeyboardInterrupt, so a script stops as on any Ctrl-C; a notebook can keep
    the best design so far::

        try:
            r = glidersim.optimize(design)
        except glidersim.SearchInterrupted as e:
            r = e.result  # r.stopped_early == "cancelled"

    Attributes:
        result: the OptimizeResult of the best design so far.
    """

    def __init__(self, message: str, *, result=None) -> None:
        super().__init__(message)
        self.result = result


class InputWarning(UserWarning):
    """Something in a glider file that does not stop it being flown but may not be what its
    author meant (an unknown key, with the closest known one)."""
