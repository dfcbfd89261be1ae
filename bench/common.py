"""What every benchmark script shares: the machine line at the top of its report, a way to
silence the C-level banners of PyBullet and panda-gym, and the ``--json`` file of its figures and
aims (which ``bench/aims.py`` makes the Benchmarks page's table of).

Importing this module also puts the checkout on ``sys.path``, so ``python bench/<script>.py``
runs from a checkout that is not installed.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import datetime
import importlib.metadata
import json
import os
import platform
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))

__all__ = ["REPO_ROOT", "version", "load_avg", "usable_cores", "machine_info", "quiet_stdout", "aim",
           "add_json_argument", "write_results"]


def version(dist: str) -> str:
    """The installed version of distribution ``dist``, or "not installed"."""
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def load_avg() -> str:
    """The 1, 5 and 15 minute load averages, or "n/a" where the OS has none."""
    return " ".join(f"{v:.2f}" for v in os.getloadavg()) if hasattr(os, "getloadavg") else "n/a"


def usable_cores() -> int | None:
    """Cores this process may run on (its affinity where the OS tells it)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count()


def machine_info(packages: Sequence[str] = ("numpy", "pybullet", "gymnasium")) -> str:
    """One line for the top of a report: Python, the versions of ``packages`` (distribution
    names), the usable cores, the platform and the load average now."""
    parts = [f"python {platform.python_version()} ({platform.python_implementation()})"]
    parts += [f"{dist} {version(dist)}" for dist in packages]
    parts += [
        f"{usable_cores()} usable cores of {os.cpu_count()}",
        f"{platform.machine()} {platform.system()} {platform.release()}",
        f"load avg {load_avg()}",
    ]
    return " | ".join(parts)


def _libc_fflush() -> None:
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Silence C-level prints on fds 1 and 2 (PyBullet's build banner on stderr, panda-gym's connect
    options on stdout) around imports and ``gym.make``; Python exceptions still show afterwards."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = (os.dup(1), os.dup(2))
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        _libc_fflush()  # C stdio buffers (a pipe is fully buffered) must empty while the fds point to /dev/null
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)


def aim(workload: str, measured: str, target: str, met: bool | None) -> dict:
    """One row of the aims table: what was measured (as printed), the aim, and whether it is met
    (``None`` where the run could not tell, e.g. without its panda-gym baseline)."""
    return {"workload": workload, "measured": measured, "aim": target, "met": met}


def add_json_argument(parser: argparse.ArgumentParser) -> None:
    """The ``--json PATH`` option every benchmark with an aim takes."""
    parser.add_argument("--json", metavar="PATH", default=None,
                        help="also write the figures and the aims to this JSON file (bench/aims.py reads it)")


def write_results(path: str | None, script: str, arguments: dict, figures: dict, aims: list[dict]) -> None:
    """Write a run's figures and aims to ``path`` (nothing when ``None``), atomically."""
    if path is None:
        return
    from agents.io import atomic_write  # not at the top: this module puts the checkout on sys.path first

    # The command line as run, but for the --json option itself.
    shown = [arg for i, arg in enumerate(sys.argv[1:])
             if arg != "--json" and sys.argv[i] != "--json" and not arg.startswith("--json=")]
    data = {"script": script, "command": " ".join(["python", f"bench/{script}.py", *shown]),
            "date": datetime.date.today().isoformat(), "arguments": arguments, "machine": machine_info(),
            "figures": figures, "aims": aims}
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(target, lambda tmp: tmp.write_text(json.dumps(data, indent=2) + "\n"))
