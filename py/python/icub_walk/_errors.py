"""Exception classes of icub_walk.

They are defined in Python so that :class:`ParameterError` can subclass both
:class:`IcubWalkError` and the built-in :class:`ValueError`; the native module
imports them from here to raise them (see ``py/src/errors.rs`` for the mapping).
"""

from typing import Any

__all__ = ["IcubWalkError", "ParameterError", "DynamicsError", "ControlError", "ScenarioError", "LogError", "ControllerError"]


class IcubWalkError(Exception):
    """Base class of every error that icub_walk raises on purpose."""

    __module__ = "icub_walk"


class ParameterError(IcubWalkError, ValueError):
    """Invalid, unreadable or unknown model parameters.

    The message names the file or the offending field, e.g. ``shank.mass_kg``.
    """

    __module__ = "icub_walk"


class DynamicsError(IcubWalkError):
    """A model evaluation failed numerically (e.g. ``M(q)`` not positive definite)."""

    __module__ = "icub_walk"


class ControlError(IcubWalkError, ValueError):
    """A control design has no valid answer for valid input.

    Raised by :func:`dlqr` when no stabilising Riccati solution exists (a mode
    on or outside the unit circle that ``B`` cannot stabilise or ``Q`` does not
    detect), or when a dense kernel fails numerically. Bad arguments raise a
    plain :class:`ValueError` instead.
    """

    __module__ = "icub_walk"


class ScenarioError(IcubWalkError, ValueError):
    """A scenario that cannot run: unreadable, an unknown key or built-in name,
    an invalid value, or a controller design that fails. The message names the
    key (with its line for TOML files) or the field.
    """

    __module__ = "icub_walk"


class LogError(IcubWalkError, ValueError):
    """A file given to :func:`read_mcap` that is not an MCAP run log of icub-walk
    (no MCAP magic, or messages without the run log's fields). A log cut short by
    a killed writer is not an error: it reads back up to its last flush.
    """

    __module__ = "icub_walk"


class ControllerError(IcubWalkError):
    """A controller given to :func:`simulate` raised, or returned something other
    than six finite torques. The run ended at that period (outcome
    ``controller_failed``); its log keeps every period before. ``result`` holds
    the :class:`SimResult` up to there; the controller's own exception is the
    ``__cause__``.
    """

    __module__ = "icub_walk"

    def __init__(self, message: str, result: Any = None) -> None:
        super().__init__(message)
        self.result = result
