"""agents.supervise: a child runs to its end, and a cancelled supervisor lets it save before re-raising."""

import _thread
import signal
import sys
import threading
import time

import pytest

from agents.supervise import exclusive_lock, run_supervised

# Exits 7 on SIGTERM (as train.py saves and exits), after saying it is ready to be stopped.
_SAVES_ON_SIGTERM = ("import signal, sys, time\n"
                     "signal.signal(signal.SIGTERM, lambda *_: sys.exit(7))\n"
                     "print('ready', flush=True)\n"
                     "time.sleep(60)\n")


def test_the_child_runs_to_its_end(tmp_path):
    codes = []
    with open(tmp_path / "log", "w") as log:
        code = run_supervised([sys.executable, "-c", "print('hello'); raise SystemExit(3)"], str(tmp_path), log,
                              on_exit=codes.append)
    assert code == 3 and codes == [3]
    assert (tmp_path / "log").read_text().strip() == "hello"


def test_a_cancelled_supervisor_sends_sigterm_and_waits_for_the_child(tmp_path):
    log_path = tmp_path / "log"

    def interrupt_when_ready():  # as Ray's cancellation (or Ctrl-C) reaches the supervisor's thread
        deadline = time.monotonic() + 30
        while "ready" not in (log_path.read_text() if log_path.exists() else "") and time.monotonic() < deadline:
            time.sleep(0.05)
        _thread.interrupt_main()

    codes = []
    # interrupt_main acts only while Python handles SIGINT; a test runner's worker process may ignore it.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    threading.Thread(target=interrupt_when_ready, daemon=True).start()
    start = time.monotonic()
    try:
        with open(log_path, "w") as log, pytest.raises(KeyboardInterrupt):
            run_supervised([sys.executable, "-c", _SAVES_ON_SIGTERM], str(tmp_path), log, on_exit=codes.append)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert codes == [7]  # the child's own exit after SIGTERM, not a kill
    assert time.monotonic() - start < 30


def test_the_lock_is_exclusive_across_processes(tmp_path):
    pytest.importorskip("fcntl")
    import subprocess

    path = tmp_path / "sub" / ".run.lock"
    probe = ("import fcntl, sys\n"
             "f = open(sys.argv[1], 'a')\n"
             "try:\n    fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)\nexcept OSError:\n    sys.exit(1)\n")
    with exclusive_lock(path):
        assert subprocess.run([sys.executable, "-c", probe, str(path)]).returncode == 1
    assert subprocess.run([sys.executable, "-c", probe, str(path)]).returncode == 0
