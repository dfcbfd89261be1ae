"""Helpers shared by ``train.py`` and ``python -m agents.evaluate``: command-line parsing and
atomic file writes."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path

import yaml

__all__ = ["parse_env_kwargs", "EnvKwargsAction", "atomic_write"]


def atomic_write(path: Path, write: Callable[[Path], object]) -> None:
    """Call ``write`` on a temporary file in the same folder, then rename it over ``path``: a
    reader never sees a half-written file, and an interrupted write leaves the old one."""
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    write(tmp)
    os.replace(tmp, path)


def parse_env_kwargs(items: list[str] | None) -> dict:
    """``["key:value", ...]`` to a dict; values are read as YAML (``54`` -> int, ``random`` ->
    str, ``0.005`` -> float, ``[1, 2]`` -> list), as rl-baselines3-zoo's ``--env-kwargs``."""
    kwargs: dict = {}
    for item in items or []:
        key, sep, value = item.partition(":")
        if not sep or not key:
            raise ValueError(f"--env-kwargs entries must look like key:value, got {item!r}")
        try:
            kwargs[key] = yaml.safe_load(value)
        except yaml.YAMLError as exc:
            raise ValueError(f"--env-kwargs {item!r}: cannot read the value {value!r}: {exc}") from None
    return kwargs


class EnvKwargsAction(argparse.Action):
    """argparse action: ``--env-kwargs a:1 b:x`` -> ``{"a": 1, "b": "x"}``, errors as usage errors."""

    def __call__(self, parser, namespace, values, option_string=None):
        try:
            setattr(namespace, self.dest, parse_env_kwargs(values))
        except ValueError as exc:
            parser.error(str(exc))
