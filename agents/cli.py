"""Command-line helpers shared by ``train.py`` and ``python -m agents.evaluate``."""

from __future__ import annotations

import argparse

import yaml

__all__ = ["parse_env_kwargs", "EnvKwargsAction"]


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
