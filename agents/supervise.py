"""A child process that saves when its parent is cancelled: how the sweep runs each ``train.py``.

The child gets its own session, so a Ctrl-C at the terminal reaches it only as the one SIGTERM this module
sends (``train.py`` saves on SIGTERM as on Ctrl-C); on Linux it also gets SIGTERM if the process that started
it dies (``setpriv --pdeathsig``), so a Ray worker killed mid-run leaves no orphan training on. An exclusive
file lock, inherited by the child, keeps two supervisors (a retried Ray task and an orphan) off one run.
"""

from __future__ import annotations

import shutil
import signal
import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO

__all__ = ["exclusive_lock", "run_supervised"]

# How long a cancelled child may take to save before it is killed (s).
SAVE_GRACE = 120.0


def _launcher() -> list[str]:
    """A prefix that sends the child SIGTERM if this process dies (Linux with util-linux; else none)."""
    setpriv = shutil.which("setpriv") if sys.platform.startswith("linux") else None
    return [setpriv, "--pdeathsig", "TERM", "--"] if setpriv else []


def exclusive_lock(path: Path) -> IO:
    """Wait for and take an exclusive lock on ``path`` (created if missing), held until the returned file
    closes, and by any child it is passed to (``pass_fds``)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle = open(path, "a")
    try:
        import fcntl  # POSIX only: the lock is skipped where it is missing

        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
    except ImportError:  # no fcntl (Windows): one supervisor per path at a time is then up to the user
        pass
    return handle


def _wait(child: subprocess.Popen) -> int:
    """``child.wait()`` in short slices: Ray cancels a task by raising KeyboardInterrupt in its thread, which
    happens only while Python code runs, never during one long blocking wait."""
    while True:
        try:
            return child.wait(timeout=0.5)
        except subprocess.TimeoutExpired:
            continue


def run_supervised(command: Sequence[str], cwd: str, log: IO, pass_fds: Sequence[int] = (),
                   on_exit: Callable[[int], None] | None = None) -> int:
    """Run ``command`` to its end, its output appended to ``log``; if this process is cancelled meanwhile
    (KeyboardInterrupt, also Ray's cancellation), SIGTERM the child, give it :data:`SAVE_GRACE` seconds to
    save, then re-raise.

    :param command: the program and its arguments
    :param cwd: its working directory
    :param log: an open file for its stdout and stderr
    :param pass_fds: file descriptors it inherits (e.g. an :func:`exclusive_lock`)
    :param on_exit: called with the child's exit code once it has exited, cancelled or not
    :return: its exit code
    """
    child = subprocess.Popen([*_launcher(), *command], cwd=cwd, stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, pass_fds=tuple(pass_fds), start_new_session=True)
    try:
        returncode = _wait(child)
    except BaseException:
        child.send_signal(signal.SIGTERM)
        try:
            returncode = child.wait(timeout=SAVE_GRACE)
        except subprocess.TimeoutExpired:
            child.kill()
            returncode = child.wait()
        if on_exit is not None:
            on_exit(returncode)
        raise
    if on_exit is not None:
        on_exit(returncode)
    return returncode
