"""The optional parts of the install (``pyproject.toml``'s extras) and the one-line error when one is missing.

The core install (``pip install jenga_gym``) is the environment, the kinematics, the report, the scripted
expert and its evaluation: numpy, Gymnasium, PyBullet, matplotlib, PyYAML, tqdm and rich. What needs more
checks for its extra with :func:`require` before importing it, so a user without it reads which extra to
install instead of a traceback from deep inside an import.
"""

from __future__ import annotations

import functools
import importlib.util
import sys
from collections.abc import Callable
from typing import TypeVar

__all__ = ["EXTRAS", "MissingExtra", "require", "exits_on_missing_extra"]

#: The modules each extra brings, by import name (the extras of ``pyproject.toml``).
EXTRAS: dict[str, tuple[str, ...]] = {
    "train": ("torch", "stable_baselines3", "sb3_contrib", "tensorboard", "minari"),
    "ray": ("ray", "rliable", "pandas"),
    "video": ("imageio", "imageio_ffmpeg"),
}


class MissingExtra(ImportError):
    """A feature was asked for whose extra is not installed; the message says what to install."""


def require(extra: str, feature: str) -> None:
    """Raise :class:`MissingExtra` unless every module of ``extra`` can be imported.

    :param extra: a key of :data:`EXTRAS`
    :param feature: what needs it, for the message (e.g. "loading an SB3 model")
    """
    if extra not in EXTRAS:
        raise ValueError(f"extra must be one of {sorted(EXTRAS)}, got {extra!r}")
    missing = [name for name in EXTRAS[extra] if importlib.util.find_spec(name) is None]
    if missing:
        raise MissingExtra(f"{feature} needs the '{extra}' extra ({', '.join(missing)} not installed): "
                           f'pip install "jenga_gym[{extra}]" (in a checkout: pip install -e ".[{extra}]")')


F = TypeVar("F", bound=Callable)


def exits_on_missing_extra(main: F) -> F:
    """A command's ``main`` that ends with the one-line :class:`MissingExtra` message (exit status 1), not a
    traceback."""

    @functools.wraps(main)
    def wrapper(*args, **kwargs):
        try:
            return main(*args, **kwargs)
        except MissingExtra as exc:
            sys.exit(f"error: {exc}")

    return wrapper  # type: ignore[return-value]
