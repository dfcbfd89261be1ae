"""Work spread over the cores of this machine or of a Ray cluster, behind one switch: ``--ray-address``.

Every command that fans out independent work (evaluation episodes, demonstration recordings, the
training runs of a sweep) takes ``--ray-address`` (:func:`add_ray_argument`):

=====================  =============================================================================
``local``              a Ray runtime started on this machine for the command, with all its cores
``local:N``            the same with N CPUs
``auto``               join the running cluster this machine belongs to (``RAY_ADDRESS``, else the
                       last ``ray start`` here)
``HOST:PORT``          join the cluster whose head node listens there (``ray start --head --port PORT``)
=====================  =============================================================================

Without the flag a command runs as it always has. :func:`ray_map` runs ``fn(item)`` for every item as
a Ray task of one CPU: when fewer CPUs are free than there are tasks, the rest wait in Ray's queue, so
the machines are never oversubscribed. Results are handed to ``on_result`` as they finish (finished
work is never lost to a later failure or a Ctrl-C) and returned in the order of the items. A task
whose worker process dies (killed, out of memory, its node lost) is run again, up to ``max_retries``
times; a task that raises is not (it would raise again).

**A cluster** is the same Python environment on every machine (this project installed, e.g. a shared
checkout with ``pip install -e .``) and, for commands that write files (a sweep), a shared
filesystem at the same path. On the head machine::

    ray start --head --port 6379 --num-cpus 8 --include-dashboard=false --disable-usage-stats
    ray start --address HEAD:6379      # on each other machine

Ray (2.5x and later) runs a cluster with token authentication: ``ray get-auth-token`` on the head
prints the token; each other machine (and the driver's) needs it in ``~/.ray/auth_token`` or in a
file ``RAY_AUTH_TOKEN_PATH`` names. Joining a cluster sets ``RAY_AUTH_MODE=token`` when a token is
there and the mode is unset (some Ray builds refuse a driver without it); ``RAY_AUTH_MODE=disabled``
is for a cluster started that way. An address nobody answers on fails within ``connect_timeout``
seconds with an error naming it and the command that starts a cluster (``ray.init`` alone would
wait minutes).

Ray is imported inside the functions that use it, never at module import: it takes about a
second to import and is only needed when ``--ray-address`` is given.
"""

from __future__ import annotations

import argparse
import logging
import os
import re
import signal
import socket
import sys
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

from tqdm import tqdm

from jenga_gym.extras import require
from jenga_gym.validation import is_int_in

__all__ = ["LOCAL", "AUTO", "RayConnectionError", "TaskError", "check_ray_address", "parse_ray_address",
           "add_ray_argument", "ray_runtime", "ray_map", "WorkerCache"]

LOCAL = "local"
AUTO = "auto"
DEFAULT_CONNECT_TIMEOUT = 5.0  # seconds; a head node on a reachable machine accepts in milliseconds
# Worker processes each run one task on one CPU: one BLAS/OpenMP thread each, or N tasks make N x cores threads.
WORKER_ENV = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}

T = TypeVar("T")
R = TypeVar("R")


class RayConnectionError(ConnectionError):
    """No Ray runtime could be started or joined at the address given (the message says why and what to do)."""


class TaskError(RuntimeError):
    """Some tasks of :func:`ray_map` raised; the others finished.

    :param errors: index of the item -> the exception its task raised
    :param results: every result in item order, None where the task failed
    :param items: the items, for the message
    """

    def __init__(self, errors: dict[int, BaseException], results: list, items: Sequence):
        self.errors = dict(sorted(errors.items()))
        self.results = results
        first, exc = next(iter(self.errors.items()))
        failed = f"all {len(items)} tasks failed" if len(self.errors) == len(items) else \
            f"{len(self.errors)} of {len(items)} tasks failed (the others finished)"
        super().__init__(f"{failed}; the first, item {first} ({_short_repr(items[first])}): "
                         f"{type(exc).__name__}: {exc}")


def _short_repr(value: Any, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


# -- the address -----------------------------------------------------------------------------------
_HOST_PORT = re.compile(r"^(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(\d{1,5})$")


def _split_host_port(address: str) -> tuple[str, int]:
    """``"host:port"`` / ``"[v6]:port"`` -> (host, port). :raise ValueError: not that form"""
    match = _HOST_PORT.match(address)
    if match is None or not 1 <= int(match.group(2)) <= 65535:
        raise ValueError(address)
    host = match.group(1)
    return host.strip("[]"), int(match.group(2))


def check_ray_address(text: str) -> str:
    """``text`` as a Ray address: ``local``, ``local:N`` (N >= 1 CPUs), ``auto`` or ``HOST:PORT`` (port 1..65535).

    :return: the address, ``local``/``auto`` in lower case
    :raise ValueError: any other value, naming it and the valid forms
    """
    value = str(text).strip()
    if value.lower() in (LOCAL, AUTO):
        return value.lower()
    if value.lower().startswith(LOCAL + ":"):
        cpus = value.split(":", 1)[1]
        if cpus.isdigit() and int(cpus) >= 1:
            return f"{LOCAL}:{int(cpus)}"
        raise ValueError(f"--ray-address {text!r}: local:N needs a CPU count N >= 1, got {cpus!r}")
    try:
        _split_host_port(value)
    except ValueError:
        raise ValueError(f"--ray-address {text!r}: expected local, local:N (N CPUs), auto, or HOST:PORT of a Ray "
                         f"head node with PORT in 1..65535 (e.g. 10.0.0.5:6379)") from None
    return value


def parse_ray_address(text: str) -> str:
    """:func:`check_ray_address` as an argparse ``type`` (its message as the usage error); without the ``ray``
    extra, :class:`jenga_gym.extras.MissingExtra` before any work starts."""
    require("ray", "--ray-address")
    try:
        return check_ray_address(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_ray_argument(parser: argparse.ArgumentParser, what: str = "the work") -> None:
    """Add ``--ray-address`` (dest ``ray_address``, default None: no Ray) to ``parser``.

    :param what: what the command spreads out, for the help text (e.g. "the episodes")
    """
    parser.add_argument(
        "--ray-address", type=parse_ray_address, default=None, metavar="local|local:N|auto|HOST:PORT",
        help=f"run {what} as Ray tasks, one CPU each: 'local' starts Ray on this machine (local:N with N CPUs), "
             f"'auto' or HOST:PORT joins a running cluster (ray start --head); default: without Ray")


def _local_cpus(address: str) -> int | None:
    """The CPU count of ``local:N`` (None for plain ``local``: all of this machine's)."""
    return int(address.split(":", 1)[1]) if ":" in address else None


def _cluster_address(address: str) -> str:
    """``HOST:PORT`` of the cluster to join: ``address`` itself, or what ``auto`` resolves to."""
    if address != AUTO:
        return address
    env = os.environ.get("RAY_ADDRESS", "").strip()
    if env and env.lower() not in (AUTO, LOCAL):
        try:
            _split_host_port(env)
        except ValueError:
            raise RayConnectionError(f"--ray-address auto: RAY_ADDRESS={env!r} is not HOST:PORT of a Ray head "
                                     f"node") from None
        return env
    try:
        # Ray's own lookup (RAY_ADDRESS, the last `ray start` recorded under /tmp/ray, running GCS processes);
        # private, but there is no public one, and ray.init("auto") on a stale record waits for minutes.
        from ray._private.services import canonicalize_bootstrap_address_or_die

        return canonicalize_bootstrap_address_or_die(AUTO)
    except ConnectionError as exc:
        raise RayConnectionError(
            f"--ray-address auto: no running Ray cluster found on this machine ({exc}). Start one with "
            f"`ray start --head --port 6379`, give its HOST:PORT, or use --ray-address local") from None


def _check_reachable(address: str, timeout: float) -> None:
    """Fail fast when nothing listens at ``address``: ``ray.init`` itself retries for minutes."""
    host, port = _split_host_port(address)
    try:
        with socket.create_connection((host, port), timeout=timeout):
            pass
    except OSError as exc:
        reason = "timed out" if isinstance(exc, TimeoutError) else (exc.strerror or str(exc))
        raise RayConnectionError(
            f"cannot reach a Ray cluster at {address} ({reason}, {timeout:g} s timeout). Start its head node on "
            f"{host} with `ray start --head --port {port}` (other machines join with `ray start --address "
            f"{address}`), or run on this machine alone with --ray-address local") from None


def _prepare_token_auth(address: str) -> None:
    """Make sure this driver can present the cluster's auth token (module docstring)."""
    mode = os.environ.get("RAY_AUTH_MODE", "").strip().lower()
    if mode == "disabled":
        return
    path_env = os.environ.get("RAY_AUTH_TOKEN_PATH")
    if path_env and not Path(path_env).expanduser().is_file():
        raise RayConnectionError(f"joining the Ray cluster at {address}: RAY_AUTH_TOKEN_PATH={path_env!r} is not a "
                                 f"file; put the head's token (`ray get-auth-token` on the head) there")
    has_token = bool(os.environ.get("RAY_AUTH_TOKEN")) or bool(path_env) or (Path.home() / ".ray" / "auth_token"
                                                                              ).is_file()
    if not has_token:
        raise RayConnectionError(
            f"joining the Ray cluster at {address}: this machine has no Ray auth token. Run `ray get-auth-token` on "
            f"the head node and save its output as ~/.ray/auth_token here (or in a file RAY_AUTH_TOKEN_PATH names); "
            f"for a cluster started with RAY_AUTH_MODE=disabled, set RAY_AUTH_MODE=disabled here too")
    if not mode:
        os.environ["RAY_AUTH_MODE"] = "token"


_running: str | None = None  # the address of the runtime ray_runtime started and has not shut down yet


@contextmanager
def ray_runtime(address: str, connect_timeout: float = DEFAULT_CONNECT_TIMEOUT) -> Iterator[None]:
    """Ray started (``local``, ``local:N``) or joined (``auto``, ``HOST:PORT``) for the ``with`` block, and shut
    down after it. A runtime already running in this process is used as it is, and left running: one that
    this function started for the same address (nested blocks), or one the caller started with ``ray.init``.

    :param address: a :func:`check_ray_address` value
    :param connect_timeout: seconds to wait for a cluster's head node to accept a connection
    :raise RayConnectionError: the cluster cannot be reached or refuses this driver
    :raise RuntimeError: this function already runs a runtime of another address in this process
    """

    require("ray", "--ray-address")
    import ray  # here, not at module import: heavy, and only needed with --ray-address

    global _running
    address = check_ray_address(address)
    if ray.is_initialized():
        if _running not in (None, address):
            raise RuntimeError(f"this process is already running the Ray runtime of --ray-address {_running}; "
                               f"it cannot join {address} as well")
        yield
        return
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no usage report to Ray's servers from a benchmark run
    if address.startswith(LOCAL):
        # Ray starts its workers at niceness 15: beside any other job on the machine they crawl (a whole build
        # got 6% of a core beside two trainings). On a runtime of its own the project's tasks are the work.
        os.environ.setdefault("RAY_worker_niceness", "0")
        # address="local" starts a new runtime even when RAY_ADDRESS points at a cluster.
        ray.init(address=LOCAL, num_cpus=_local_cpus(address), include_dashboard=False,
                 logging_level=logging.WARNING)
    else:
        target = _cluster_address(address)
        _check_reachable(target, connect_timeout)
        _prepare_token_auth(target)
        try:
            ray.init(address=target, logging_level=logging.WARNING)
        except (ConnectionError, ray.exceptions.AuthenticationError) as exc:
            raise RayConnectionError(f"joining the Ray cluster at {target} failed: {exc}") from exc
    _running = address
    try:
        yield
    finally:
        _running = None
        ray.shutdown()


# -- the tasks -------------------------------------------------------------------------------------
class WorkerCache:
    """What a worker process (a Ray worker or a pool process) keeps from one task to the next: an
    environment and what goes with it (a policy, an expert), made again only when the task's key changes.

    The entries are a dict; its ``"env"``, if any, is closed when the entries are made anew or cleared.
    """

    def __init__(self) -> None:
        self._key: Any = None
        self.entries: dict[str, Any] = {}

    def get(self, key: Any, make: Callable[[], dict[str, Any]]) -> dict[str, Any]:
        """The entries for ``key``: the kept ones when the last call had the same key, else ``make()``'s."""
        if not self.entries or self._key != key:
            self.clear()
            self.entries = make()
            self._key = key
        return self.entries

    def clear(self) -> None:
        """Close the kept environment and forget everything."""
        env = self.entries.pop("env", None)
        if env is not None:
            env.close()
        self.entries = {}
        self._key = None


def _run_in_worker(fn: Callable[[T], R], item: T) -> R:
    """``fn(item)`` in a Ray worker, on one thread: the task holds one CPU. OpenMP/BLAS read their thread count
    when loaded, so it is set before ``fn`` imports torch; a worker that imported torch for an earlier task
    keeps its pool, so that pool is set too. Subprocesses of ``fn`` inherit the variables.

    SIGINT is Ray's way to cancel a running task (a KeyboardInterrupt in it); a runtime started from a
    background job inherits SIGINT ignored, which made every cancellation wait out its grace, so the worker
    takes it back."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler)
    os.environ.update(WORKER_ENV)
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(1)
    return fn(item)


def _check_capacity(num_cpus: float) -> None:
    """A task that asks for more CPUs than any node has would wait forever in Ray's queue."""
    import ray  # heavy (~1 s, many modules): only when work goes to Ray

    largest = max((node.get("Resources", {}).get("CPU", 0.0) for node in ray.nodes() if node.get("Alive")),
                  default=0.0)
    if largest < num_cpus:
        raise ValueError(f"each task needs {num_cpus:g} CPUs but the largest node of the Ray runtime has "
                         f"{largest:g}; start the nodes with more (ray start --num-cpus N) or use local:N")


def ray_map(fn: Callable[[T], R], items: Iterable[T], address: str | None = None, *, desc: str = "tasks",
            num_cpus: float | Callable[[T], float] = 1, max_retries: int = 3,
            on_result: Callable[[int, R], None] | None = None, progress: bool = True,
            connect_timeout: float = DEFAULT_CONNECT_TIMEOUT, cancel_grace: float = 60.0) -> list[R]:
    """``[fn(item) for item in items]``, each call a Ray task (module docstring), or in this process when
    ``address`` is None.

    ``fn`` must be importable by the workers (a module-level function of an installed package, or a
    :func:`functools.partial` of one); it is sent to the object store once, not with every task.

    :param fn: the work of one item
    :param items: the items; each is pickled into its task
    :param address: a :func:`check_ray_address` value, or None to run here, one item after another
    :param desc: the progress bar's label
    :param num_cpus: CPUs each task holds (more than 1 for work that starts its own processes), or a function of
        the item giving them
    :param max_retries: times a task whose worker died is run again
    :param on_result: called in this process as ``on_result(index, result)`` as each task finishes, in
        finishing order (e.g. to write the result at once)
    :param progress: show a progress bar on stderr
    :param connect_timeout: seconds to wait for a cluster's head node (:func:`ray_runtime`)
    :param cancel_grace: on Ctrl-C, seconds to wait for the running tasks to stop (they get a KeyboardInterrupt)
    :return: the results, in the order of ``items``
    :raise TaskError: after every other task has finished, when some raised (``.results`` has the rest)
    :raise RayConnectionError: no Ray runtime at ``address``
    """

    items = list(items)
    cpus = [float(num_cpus(item) if callable(num_cpus) else num_cpus) for item in items]
    bad = next((n for n in cpus if not n > 0), None)
    if bad is not None:
        raise ValueError(f"num_cpus must be > 0, got {bad!r}")
    if not is_int_in(max_retries, 0):
        raise ValueError(f"max_retries must be an int >= 0, got {max_retries!r}")
    results: list = [None] * len(items)
    errors: dict[int, BaseException] = {}
    def new_bar():
        return tqdm(total=len(items), desc=desc, disable=not progress, file=sys.stderr, dynamic_ncols=True)

    bar = None

    def finished(index: int, value) -> None:
        results[index] = value
        if on_result is not None:
            on_result(index, value)
        bar.update(1)

    try:
        if address is None:
            bar = new_bar()
            for index, item in enumerate(items):
                try:
                    value = fn(item)
                except Exception as exc:  # as with Ray: the other items still run
                    errors[index] = exc
                    bar.update(1)
                    continue
                finished(index, value)
        elif items:
            with ray_runtime(address, connect_timeout):
                bar = new_bar()  # once connected: an unreachable address fails before any bar is drawn
                _map_on_ray(fn, items, cpus, max_retries, finished, errors, bar, cancel_grace)
    finally:
        if bar is not None:
            bar.close()
    if errors:
        raise TaskError(errors, results, items)
    return results


def _map_on_ray(fn, items: list, cpus: list[float], max_retries: int, finished: Callable[[int, Any], None],
                errors: dict[int, BaseException], bar, cancel_grace: float) -> None:
    import ray  # heavy (~1 s, many modules): only when work goes to Ray

    _check_capacity(max(cpus))
    # No runtime_env for the thread variables: a second worker pool would cost seconds per worker.
    task = ray.remote(max_retries=max_retries)(_run_in_worker)
    fn_ref = ray.put(fn)
    refs = [task.options(num_cpus=n).remote(fn_ref, item) for item, n in zip(items, cpus, strict=True)]
    index_of = {ref: i for i, ref in enumerate(refs)}
    pending = list(refs)
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                try:
                    value = ray.get(ref)
                except ray.exceptions.RayTaskError as exc:  # fn raised: the exception of fn's own type
                    errors[index_of[ref]] = exc.as_instanceof_cause()
                    bar.update(1)
                    continue
                except ray.exceptions.RayError as exc:  # the worker died more often than max_retries allows
                    errors[index_of[ref]] = exc
                    bar.update(1)
                    continue
                finished(index_of[ref], value)
    except BaseException:
        # Ctrl-C (or a failing on_result): a running task gets a KeyboardInterrupt (a training run then saves and
        # stops), a queued one never starts. Waiting for them keeps ray.shutdown from killing half-written work.
        for ref in pending:
            ray.cancel(ref, force=False)
        try:
            ray.wait(pending, num_returns=len(pending), timeout=cancel_grace)
        except KeyboardInterrupt:  # a second Ctrl-C: stop now
            pass
        raise
