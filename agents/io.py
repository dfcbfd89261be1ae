"""Writing files so that a reader never sees half of one: every run file, result and figure goes through here."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

__all__ = ["atomic_write"]


def atomic_write(path: Path, write: Callable[[Path], object]) -> None:
    """Call ``write`` on a temporary file in the same folder, then rename it over ``path``: a
    reader never sees a half-written file, and an interrupted write leaves the old one."""
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    write(tmp)
    os.replace(tmp, path)
