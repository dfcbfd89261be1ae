"""agents.distributed: --ray-address, ray_map on a local runtime and on a head node started here.

Only this machine is ever reached: a local runtime, a refused port on 127.0.0.1, and a head node
started by the test (``ray start --head --block``) and stopped by SIGTERM to that one process.
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

from agents.distributed import (  # noqa: E402
    RayConnectionError,
    TaskError,
    add_ray_argument,
    check_ray_address,
    ray_map,
    ray_runtime,
)

REPO = Path(__file__).resolve().parent.parent
RAY_CLI = Path(sys.executable).with_name("ray")
# The workers cannot import this test module (it is not installed): send its functions by value.
ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])


def _square_after(item: tuple[int, float]) -> int:
    value, delay = item
    time.sleep(delay)
    return value * value


def _fails_on_three(x: int) -> int:
    if x == 3:
        raise ValueError(f"three is refused (item {x})")
    return x + 100


def _dies_first_time(item: tuple[str, int]) -> tuple[int, int]:
    """Kill this worker process the first time (the marker file says whether it has run before)."""
    marker, value = item
    path = Path(marker)
    if not path.exists():
        path.write_text(str(os.getpid()))
        os._exit(1)
    return value * 10, int(path.read_text())


def _busy_interval(_: int) -> tuple[float, float]:
    start = time.time()
    time.sleep(0.8)
    return start, time.time()


def _worker_threads(_: int) -> tuple[str | None, int]:
    import torch

    return os.environ.get("OMP_NUM_THREADS"), torch.get_num_threads()


def _gone(pid: int) -> bool:
    """Whether process ``pid`` has exited (a zombie not yet reaped by its parent counts as exited)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    stat = Path(f"/proc/{pid}/stat")
    return stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] in ("Z", "X")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# -- the address -----------------------------------------------------------------------------------
@pytest.mark.parametrize("text, expected", [("local", "local"), ("LOCAL", "local"), ("local:3", "local:3"),
                                            ("auto", "auto"), ("10.1.2.3:6379", "10.1.2.3:6379"),
                                            ("head.example:1", "head.example:1"), ("[::1]:6379", "[::1]:6379")])
def test_valid_addresses(text, expected):
    assert check_ray_address(text) == expected


@pytest.mark.parametrize("text", ["", "local:0", "local:x", "head", "head:", ":6379", "head:0", "head:70000",
                                  "head:port", "ray://head:10001"])
def test_invalid_addresses_are_usage_errors_naming_the_value(text, capsys):
    with pytest.raises(ValueError, match="--ray-address"):
        check_ray_address(text)
    parser = argparse.ArgumentParser(prog="cmd")
    add_ray_argument(parser, "the episodes")
    with pytest.raises(SystemExit) as exit_info:
        parser.parse_args(["--ray-address", text])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert repr(text) in err
    assert "HOST:PORT" in err or "local:N" in err


def test_flag_defaults_to_no_ray():
    parser = argparse.ArgumentParser()
    add_ray_argument(parser)
    assert parser.parse_args([]).ray_address is None
    assert parser.parse_args(["--ray-address", "local:2"]).ray_address == "local:2"


def test_module_and_serial_path_do_not_import_ray():
    code = ("import sys; from agents.distributed import ray_map; "
            "r = ray_map(abs, [-1, -2, 3], progress=False); print(r, 'ray' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=REPO).stdout
    assert out.split() == ["[1,", "2,", "3]", "False"]


# -- serial and local runs -------------------------------------------------------------------------
def test_serial_path_keeps_going_past_a_failure():
    seen = []
    with pytest.raises(TaskError) as info:
        ray_map(_fails_on_three, [1, 2, 3, 4], on_result=lambda i, r: seen.append((i, r)), progress=False)
    assert info.value.results == [101, 102, None, 104]
    assert seen == [(0, 101), (1, 102), (3, 104)]
    assert isinstance(info.value.errors[2], ValueError) and "item 2" in str(info.value)


def test_local_runtime_same_results_as_serial_in_order():
    # The first items sleep longest, so they finish last: the order returned is still the items'.
    items = [(i, 0.15 * (5 - i)) for i in range(6)]
    finished = []
    assert not ray.is_initialized()
    got = ray_map(_square_after, items, "local:2", desc="squares", progress=False,
                  on_result=lambda i, r: finished.append(i))
    assert not ray.is_initialized()  # the runtime ray_map started is shut down again
    assert got == [_square_after((v, 0.0)) for v, _ in items] == [0, 1, 4, 9, 16, 25]
    assert sorted(finished) == list(range(6))
    assert finished != list(range(6)), "tasks on 2 CPUs should finish out of submission order"


def test_a_local_runtime_runs_its_workers_at_this_process_priority():
    # Ray's default puts workers at niceness 15, where a build beside two trainings got 6% of a core.
    assert ray_map(os.nice, [0], "local:1", progress=False) == [os.nice(0)]


@pytest.fixture(scope="class")
def local_ray():
    """One local runtime for the tests of a class (ray_map uses a runtime already running as it is)."""
    with ray_runtime("local:2"):
        yield
    assert not ray.is_initialized()


@pytest.mark.usefixtures("local_ray")
class TestOnOneLocalRuntime:
    def test_worker_runs_torch_on_one_thread(self):
        results = ray_map(_worker_threads, [0, 1], "local:2", progress=False)
        assert results == [("1", 1), ("1", 1)]
        assert ray.is_initialized()  # a runtime started outside is left running

    def test_tasks_beyond_the_free_cpus_wait_their_turn(self):
        intervals = ray_map(_busy_interval, range(6), "local:2", progress=False)
        # The most tasks running at one moment: at each start, count the intervals that cover it.
        most = max(sum(s <= start < e for s, e in intervals) for start, _ in intervals)
        assert most == 2  # two CPUs: two at a time, never more, and not one after another

    def test_a_task_that_raises_is_reported_after_the_others_finish(self):
        with pytest.raises(TaskError) as info:
            ray_map(_fails_on_three, range(6), "local:2", progress=False)
        assert info.value.results == [100, 101, 102, None, 104, 105]
        assert isinstance(info.value.errors[3], ValueError)
        assert "1 of 6 tasks failed" in str(info.value) and "three is refused" in str(info.value)

    def test_a_task_whose_worker_dies_is_retried_and_kept(self, tmp_path):
        items = [(str(tmp_path / f"ran_{i}"), i) for i in range(3)]
        kept = {}
        results = ray_map(_dies_first_time, items, "local:2", max_retries=2, progress=False,
                          on_result=lambda i, r: kept.setdefault(i, r))
        assert [r[0] for r in results] == [0, 10, 20]
        assert kept == dict(enumerate(results))
        for _, killed_pid in results:  # the first attempt's worker is gone: the value came from a retry
            assert _gone(killed_pid)

    def test_without_retries_a_dead_worker_fails_the_task(self, tmp_path):
        items = [(str(tmp_path / "ran_0"), 0)]
        with pytest.raises(TaskError) as info:
            ray_map(_dies_first_time, items, "local:2", max_retries=0, progress=False)
        assert "WorkerCrashedError" in str(info.value) or "died" in str(info.value).lower()

    def test_a_task_larger_than_any_node_is_refused(self):
        with pytest.raises(ValueError, match="needs 3 CPUs"):
            ray_map(abs, [1], "local:2", num_cpus=3, progress=False)

    def test_another_address_is_refused_while_it_runs(self):
        with pytest.raises(RuntimeError, match="local:2.*cannot join 127.0.0.1:1"):
            with ray_runtime("127.0.0.1:1"):
                pass


# -- cluster addresses -----------------------------------------------------------------------------
def test_unreachable_address_fails_fast_and_names_it():
    address = f"127.0.0.1:{_free_port()}"
    start = time.perf_counter()
    with pytest.raises(RayConnectionError) as info:
        ray_map(abs, [1, 2], address, progress=False, connect_timeout=3)
    # Failing at all is the point: Ray's own wait for an absent head node is minutes. The bound holds on a
    # loaded machine (importing Ray alone can take 10 s there), the 3 s connect timeout plus start-up.
    assert time.perf_counter() - start < 60
    message = str(info.value)
    assert address in message and "ray start --head" in message and "--ray-address local" in message


def test_auto_follows_ray_address(monkeypatch):
    address = f"127.0.0.1:{_free_port()}"
    monkeypatch.setenv("RAY_ADDRESS", address)
    with pytest.raises(RayConnectionError, match=address.replace(".", r"\.")):
        with ray_runtime("auto", connect_timeout=3):
            pass


def test_auto_refuses_a_malformed_ray_address(monkeypatch):
    monkeypatch.setenv("RAY_ADDRESS", "ray://somewhere")
    with pytest.raises(RayConnectionError, match="RAY_ADDRESS='ray://somewhere' is not HOST:PORT"):
        with ray_runtime("auto"):
            pass


@pytest.fixture
def listening_port():
    """A plain TCP port that accepts connections (not Ray): the reachability check passes, the rest does not."""
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(4)
        yield server.getsockname()[1]


def test_missing_token_file_is_named(monkeypatch, listening_port, tmp_path):
    monkeypatch.delenv("RAY_AUTH_MODE", raising=False)
    monkeypatch.setenv("RAY_AUTH_TOKEN_PATH", str(tmp_path / "no_token"))
    with pytest.raises(RayConnectionError, match="RAY_AUTH_TOKEN_PATH=.*no_token.*ray get-auth-token"):
        with ray_runtime(f"127.0.0.1:{listening_port}"):
            pass


def test_no_token_at_all_says_where_to_put_one(monkeypatch, listening_port, tmp_path):
    for name in ("RAY_AUTH_MODE", "RAY_AUTH_TOKEN", "RAY_AUTH_TOKEN_PATH"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path))  # no ~/.ray/auth_token there
    with pytest.raises(RayConnectionError, match=r"no Ray auth token.*~/\.ray/auth_token.*RAY_AUTH_MODE=disabled"):
        with ray_runtime(f"127.0.0.1:{listening_port}"):
            pass


_DRIVER = """
import json, os, socket, sys
from agents.distributed import ray_map, ray_runtime

def where(x):
    return x * x, os.getpid()

import ray
ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
with ray_runtime(sys.argv[1], connect_timeout=5):
    cpus = ray.cluster_resources().get("CPU")
    results = ray_map(where, range(5), sys.argv[1], progress=False)
print(json.dumps({"cpus": cpus, "results": results, "auth_mode": os.environ.get("RAY_AUTH_MODE")}))
"""


def _wait_for_port(port: int, process: subprocess.Popen, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"ray start exited with {process.returncode}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1):
                return
        except OSError:
            time.sleep(0.5)
    raise TimeoutError(f"the head node did not listen on {port} within {timeout} s")


def _descendants(pid: int) -> set[int]:
    """Every live process below ``pid`` (from /proc)."""
    parent_of = {}
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                parent_of[int(proc.name)] = int((proc / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except OSError:
                continue
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parent_of.items() if parent in frontier} - found
        found |= frontier
    return found


class HeadNode:
    """``ray start --head --block`` on this machine, with a token of its own; :meth:`stop` sends SIGTERM to that one
    process, by its PID (it drains and stops the whole node; docs/benchmarks.md, Ray)."""

    def __init__(self, folder: Path, cpus: int = 3):
        self.port = _free_port()
        self.address = f"127.0.0.1:{self.port}"
        self.folder = folder
        token = folder / "auth_token"
        token.write_text(secrets.token_hex(32))
        self.env = {**os.environ, "RAY_AUTH_TOKEN_PATH": str(token), "RAY_USAGE_STATS_ENABLED": "0"}
        for name in ("RAY_AUTH_MODE", "RAY_AUTH_TOKEN", "RAY_ADDRESS"):
            self.env.pop(name, None)
        self.process = subprocess.Popen(
            [str(RAY_CLI), "start", "--head", "--block", "--port", str(self.port), "--num-cpus", str(cpus),
             "--include-dashboard=false", "--disable-usage-stats"], env=self.env, cwd=folder,
            stdout=open(folder / "head.log", "w"), stderr=subprocess.STDOUT)
        try:
            _wait_for_port(self.port, self.process, timeout=90)
        except BaseException:
            self.stop()
            raise

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
        try:
            self.process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


@pytest.fixture(scope="class")
def head_node(tmp_path_factory):
    """One head node for the tests of a class (starting one takes seconds); stopped after them if a test has
    not stopped it."""
    node = HeadNode(tmp_path_factory.mktemp("head"))
    yield node
    node.stop()


@pytest.mark.usefixtures("head_node")
class TestOnAHeadNodeStartedHere:
    """In this order: a driver on the head node, an evaluation through its address, then the node stopped."""

    def test_a_driver_joins_it_and_runs_tasks_there(self, head_node, tmp_path):
        driver = tmp_path / "driver.py"
        driver.write_text(_DRIVER)
        done = subprocess.run([sys.executable, str(driver), head_node.address], env=head_node.env,
                              capture_output=True, text=True, timeout=120, cwd=REPO)
        assert done.returncode == 0, done.stderr[-3000:]
        report = json.loads(done.stdout.strip().splitlines()[-1])
        # 3 CPUs, not this machine's count: a driver that reports 3 is on this head node, not a runtime of its own.
        assert report["cpus"] == 3
        assert [r[0] for r in report["results"]] == [x * x for x in range(5)]
        assert report["auth_mode"] == "token"
        # A driver with another token is refused, with the address and the fix in the message.
        wrong = tmp_path / "wrong_token"
        wrong.write_text(secrets.token_hex(32))
        refused = subprocess.run([sys.executable, str(driver), head_node.address],
                                 env={**head_node.env, "RAY_AUTH_TOKEN_PATH": str(wrong)}, capture_output=True,
                                 text=True, timeout=120, cwd=REPO)
        assert refused.returncode != 0
        assert "RayConnectionError" in refused.stderr and "ray get-auth-token" in refused.stderr

    def test_an_evaluation_through_its_address(self, head_node, tmp_path):
        from agents.evaluate import evaluate, summarize

        out = tmp_path / "eval"
        done = subprocess.run([sys.executable, "-m", "agents.evaluate", "--policy", "scripted", "--policy", "random",
                               "--episodes", "2", "--env-kwargs", "start_layers:17", "--ray-address",
                               head_node.address, "--output", str(out), "--no-progress"], env=head_node.env,
                              capture_output=True, text=True, timeout=300, cwd=REPO)
        assert done.returncode == 0, done.stderr[-3000:]
        data = json.loads((out / "results.json").read_text())
        assert data["settings"]["ray_address"] == head_node.address
        here = summarize(evaluate(["scripted", "random"], {"start_layers": 17}, episodes=2, progress=False))
        for name, row in here.items():  # the episodes on the head node are this machine's serial ones
            assert {k: v for k, v in data["summary"][name].items() if k != "wall_seconds"} == \
                {k: v for k, v in json.loads(json.dumps(row)).items() if k != "wall_seconds"}
        assert data["summary"]["scripted"]["blocks_placed"] == 2 and data["summary"]["random"]["blocks_placed"] == 0

    def test_stopping_it_stops_that_node_and_only_that_node(self, head_node):
        node_processes = _descendants(head_node.process.pid)
        assert len(node_processes) >= 2  # at least its GCS server and raylet
        # Another Ray runtime on this machine, which must outlive the head node.
        with ray_runtime("local:1"):
            head_node.stop()
            assert head_node.process.returncode is not None
            deadline = time.monotonic() + 30
            while not all(_gone(pid) for pid in node_processes) and time.monotonic() < deadline:
                time.sleep(0.5)
            assert [pid for pid in node_processes if not _gone(pid)] == []
            with pytest.raises(OSError):
                socket.create_connection(("127.0.0.1", head_node.port), timeout=2).close()
            assert ray_map(abs, [-4, 5], "local:1", progress=False) == [4, 5]  # the other runtime still works


class _Closable:
    closed = 0

    def close(self) -> None:
        _Closable.closed += 1


def test_worker_cache_makes_once_per_key_and_closes_the_old_env():
    from agents.distributed import WorkerCache

    cache, made = WorkerCache(), []

    def make():
        made.append(1)
        return {"env": _Closable()}

    first = cache.get("a", make)
    assert cache.get("a", make) is first and len(made) == 1
    cache.get("b", make)
    assert len(made) == 2 and _Closable.closed == 1
    cache.clear()
    assert _Closable.closed == 2 and cache.entries == {}
