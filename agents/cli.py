"""Helpers shared by the commands: command-line parsing, YAML settings, and stopping on a signal."""

from __future__ import annotations

import argparse
import dataclasses
import signal
from collections.abc import Iterator
from contextlib import contextmanager

import yaml

from jenga_gym.validation import is_int_in

__all__ = ["parse_env_kwargs", "EnvKwargsAction", "signals_interrupt", "check_int_setting", "settings_from_yaml"]


def check_int_setting(entry: str, name: str, value, low: int, high: int) -> None:
    """Raise ``ValueError`` unless ``value`` of the YAML setting ``entry.name`` is an int (not a bool) in
    [``low``, ``high``], naming it and the range."""
    if not is_int_in(value, low, high):
        raise ValueError(f"{entry}.{name} must be an int in [{low}, {high}], got {value!r}")


def settings_from_yaml(cls: type, entry: dict | None, name: str):
    """The frozen dataclass ``cls`` of a YAML entry ``name`` (absent: its defaults); a key that is not one of its
    fields is refused, naming the valid ones."""
    entry = dict(entry or {})
    valid = [f.name for f in dataclasses.fields(cls)]
    unknown = set(entry) - set(valid)
    if unknown:
        raise ValueError(f"{name} has unknown keys {sorted(unknown)}; valid: {', '.join(valid)}")
    return cls(**entry)


@contextmanager
def signals_interrupt() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM raise KeyboardInterrupt, as a terminal's Ctrl-C does, so a kill by
    PID stops a command as cleanly as Ctrl-C. SIGINT is set explicitly: a shell starts a background job with
    SIGINT ignored, and Python then keeps it ignored. The previous handlers come back afterwards."""
    previous = {sig: signal.signal(sig, signal.default_int_handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def parse_env_kwargs(items: list[str] | None, flag: str = "--env-kwargs") -> dict:
    """``["key:value", ...]`` to a dict; values are read as YAML (``54`` -> int, ``random`` ->
    str, ``0.005`` -> float, ``[1, 2]`` -> list), as rl-baselines3-zoo's ``--env-kwargs``; errors name
    ``flag``."""
    kwargs: dict = {}
    for item in items or []:
        key, sep, value = item.partition(":")
        if not sep or not key:
            raise ValueError(f"{flag} entries must look like key:value, got {item!r}")
        try:
            kwargs[key] = yaml.safe_load(value)
        except yaml.YAMLError as exc:
            raise ValueError(f"{flag} {item!r}: cannot read the value {value!r}: {exc}") from None
    return kwargs


class EnvKwargsAction(argparse.Action):
    """argparse action: ``--env-kwargs a:1 b:x`` -> ``{"a": 1, "b": "x"}``, errors as usage errors."""

    def __call__(self, parser, namespace, values, option_string=None):
        try:
            setattr(namespace, self.dest, parse_env_kwargs(values, option_string or "--env-kwargs"))
        except ValueError as exc:
            parser.error(str(exc))
