"""Where a bench's runs execute (:mod:`pyhhpso.bench.runner`): the work as a worker runs it (one
seeded plan as a run record, chunks of them), over local worker processes or as Ray tasks.
Each run is a seeded :func:`pyhhpso.plan` call, so the results do not depend on the executor.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import hashlib
import math
import multiprocessing
import os
import signal
import socket
import sys
import tempfile
from typing import Any, Callable, Sequence

from .._core import LIMITS, Scenario
from ..planner import plan

#: Called with the number of runs as each chunk finishes.
Progress = Callable[[int], None]

# --- the work, as run in a worker ----------------------------------------------------------

#: Scenarios a worker process has loaded, by the digest of their JSON texts: a worker loads
#: a bench's scenarios once, however many chunks it runs.
_WORKER_SCENARIOS: dict[str, dict[str, Scenario]] = {}


def _digest(texts: dict[str, str]) -> str:
    h = hashlib.sha1()
    for label, text in texts.items():
        h.update(label.encode() + b"\0" + text.encode() + b"\0")
    return h.hexdigest()


def _install_scenarios(texts: dict[str, str]) -> str:
    key = _digest(texts)
    if key not in _WORKER_SCENARIOS:
        _WORKER_SCENARIOS[key] = {label: Scenario.from_json(t) for label, t in texts.items()}
    return key


def run_one(scenario: Scenario, label: str, algorithm: str, mode: str,
            seed: int) -> dict[str, Any]:
    """One seeded plan as a run record (with its waypoints, which the bench keeps only for
    the best run of each scenario, algorithm and mode)."""
    r = plan(scenario, algorithm=algorithm, seed=seed, paper=(mode == "paper"))
    return {
        "scenario": label, "algorithm": algorithm, "mode": mode, "seed": seed,
        "success": bool(r.success), "strict_success": bool(r.strict_success),
        "fitness": float(r.fitness), "objective": float(r.objective),
        "constraint_value": float(r.constraint_value), "time_s": float(r.time_s),
        "evaluations": int(r.evaluations), "iterations": int(r.iterations),
        "history_fitness": [float(v) for v in r.history_fitness],
        "history_constraint_value": [float(v) for v in r.history_constraint_value],
        "waypoints": r.waypoints.tolist(),
    }


Task = tuple  # (index, scenario label, algorithm, mode, seed)


def run_chunk(texts: dict[str, str], tasks: Sequence[Task]) -> list[tuple[int, dict]]:
    """Run a chunk of tasks; the same function runs in a local worker and in a Ray task."""
    scenarios = _WORKER_SCENARIOS[_install_scenarios(texts)]
    return [(index, run_one(scenarios[label], label, algorithm, mode, seed))
            for index, label, algorithm, mode, seed in tasks]


def _chunks(tasks: list[Task], workers: int) -> list[list[Task]]:
    # About 16 chunks per worker: few enough that process overhead stays small (a chunk
    # is hundreds of ms of planning), many enough for load balance and a live progress bar.
    size = max(1, math.ceil(len(tasks) / (16 * max(1, workers))))
    return [tasks[i:i + size] for i in range(0, len(tasks), size)]


# --- executors -----------------------------------------------------------------------------

class LocalExecutor:
    """Runs chunks over ``jobs`` local worker processes (``jobs`` = 1: in this process)."""

    def __init__(self, jobs: int = 1):
        if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
            raise ValueError(f"jobs must be an integer >= 1, got {jobs!r}")
        self.jobs = jobs
        self.workers = jobs
        self.name = "local"

    def __enter__(self) -> "LocalExecutor":
        return self

    def __exit__(self, *exc: Any) -> None:
        return None

    def run(self, texts: dict[str, str], tasks: list[Task],
            progress: Progress | None) -> list[tuple[int, dict]]:
        results: list[tuple[int, dict]] = []
        if self.jobs == 1:
            for chunk in _chunks(tasks, 1):
                results.extend(run_chunk(texts, chunk))
                if progress:
                    progress(len(chunk))
            return results
        # fork where the platform has it (Linux): quick to start, and it works whatever
        # the main module is (spawn re-imports it, which fails for a script read from
        # stdin). Each worker loads the scenarios from their JSON once, with its first chunk.
        fork = sys.platform.startswith("linux") and \
            "fork" in multiprocessing.get_all_start_methods()
        context = multiprocessing.get_context("fork" if fork else "spawn")
        pool = concurrent.futures.ProcessPoolExecutor(self.jobs, mp_context=context,
                                                      initializer=_worker_signals)
        try:
            futures = [pool.submit(run_chunk, texts, chunk)
                       for chunk in _chunks(tasks, self.jobs)]
            for f in concurrent.futures.as_completed(futures):
                done = f.result()
                results.extend(done)
                if progress:
                    progress(len(done))
        except BaseException:
            _stop_pool(pool)
            raise
        pool.shutdown(wait=True)
        return results


def _worker_signals() -> None:
    """In each worker: a Ctrl-C at the terminal reaches the whole process group, but only
    the parent acts on it (it stops the workers); SIGTERM ends a worker at once (forked
    workers would otherwise inherit the CLI's handlers and print their own tracebacks)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _stop_pool(pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """Stop a pool's workers now, mid-plan: cancel what has not started, terminate the
    processes (a plan in progress cannot be asked to stop across processes) and reap them,
    so that no orphan is left."""
    processes = list(getattr(pool, "_processes", {}).values())  # no public handle (3.9-3.13)
    manager = getattr(pool, "_executor_manager_thread", None)  # None once shut down
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(2.0)
        if p.is_alive():
            p.kill()
            p.join()
    # Then wait for the pool's manager thread, which closes its wake-up pipe: exiting while
    # it does makes concurrent.futures' exit hook write to a closed pipe (a traceback).
    pool.shutdown(wait=True)
    # And forget its wake-up pipe, which that hook may still write to.
    if manager is not None:
        getattr(concurrent.futures.process, "_threads_wakeups", {}).pop(manager, None)


@contextlib.contextmanager
def _captured_stderr():
    """Send what is written to file descriptor 2 (C++ code included) to a temporary file
    for the body; yields the list of its non-empty lines, filled when the body ends."""
    lines: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield lines
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            lines.extend(line for line in sink.read().decode(errors="replace").splitlines()
                         if line.strip())


#: What an HTTP/2 client sends first (RFC 9113, 3.4), then an empty SETTINGS frame.
_HTTP2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + b"\x00\x00\x00\x04\x00\x00\x00\x00\x00"


def _answers_http2(conn: socket.socket) -> bool:
    """Whether the peer answers an HTTP/2 preface with a SETTINGS frame, as every gRPC
    server (Ray's GCS and its client server) does; a plain HTTP/1 server does not."""
    conn.sendall(_HTTP2_PREFACE)
    header = b""
    while len(header) < 9:
        chunk = conn.recv(9 - len(header))
        if not chunk:
            return False
        header += chunk
    return header[3] == 0x04  # the frame type: SETTINGS


def _check_reachable(address: str, timeout_s: float = 3.0) -> None:
    """Fail fast with one line if a host:port Ray address does not answer (ray.init would
    otherwise retry for a long time)."""
    if address in ("auto", "local"):
        return
    rest = address.split("://", 1)[1] if "://" in address else address
    host, sep, port = rest.rpartition(":")
    if not sep:
        host, port = rest, "10001" if address.startswith("ray://") else "6379"
    host = host.strip("[]")
    try:
        port_number = int(port)
    except ValueError:
        raise ValueError(f"Ray address must be HOST:PORT, ray://HOST:PORT or auto, got "
                         f"{address!r}") from None
    try:
        with socket.create_connection((host, port_number), timeout=timeout_s) as conn:
            speaks_grpc = _answers_http2(conn)
    except OSError as exc:
        reason = exc.strerror or str(exc) or type(exc).__name__
        raise ValueError(f"cannot reach the Ray cluster at {address}: {reason}") from None
    if not speaks_grpc:  # Ray would wait on it for minutes
        raise ValueError(f"{address} answers, but not as a Ray cluster (no gRPC there)")


class RayExecutor:
    """Runs chunks as Ray tasks: on the cluster at ``address`` (HOST:PORT, ray://HOST:PORT,
    auto), or with no address on a local Ray instance of ``jobs`` CPUs and a small object
    store. Entering connects (or starts) Ray and raises ValueError with one line if it
    cannot; leaving shuts down what entering started."""

    def __init__(self, address: str | None = None, jobs: int = 1):
        if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
            raise ValueError(f"jobs must be an integer >= 1, got {jobs!r}")
        self.address = address or None
        self.jobs = jobs
        self.workers = jobs
        self.name = f"ray:{self.address}" if self.address else "ray:local"
        self._ray: Any = None
        self._started = False

    def __enter__(self) -> "RayExecutor":
        if self.address:
            _check_reachable(self.address)
        # Quiet: no usage-stats notice, no INFO logs, no worker output; and a join that
        # gives up after LIMITS' seconds (Ray retries about once a second).
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        os.environ.setdefault("RAY_NUM_REDIS_GET_RETRIES", str(int(LIMITS["ray_connect_seconds"])))
        try:
            import ray  # noqa: PLC0415 - optional dependency
        except ImportError:
            raise ValueError("--ray needs Ray: pip install 'hhpso[ray]'") from None
        import logging  # noqa: PLC0415

        self._ray = ray
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False,
                                      "logging_level": logging.ERROR}
            if self.address:
                kwargs["address"] = self.address
            else:
                kwargs.update(num_cpus=self.jobs, object_store_memory=100 * 1024**2)
            # Ray puts the driver's current folder on its workers' sys.path: from a source
            # checkout, that folder's pyhhpso/ (without the compiled _core) would shadow
            # the installed package. So Ray starts from a neutral folder.
            here = os.getcwd()
            try:
                os.chdir(tempfile.gettempdir())
                with _captured_stderr() as noise:  # Ray's C++ core logs each retry there
                    ray.init(**kwargs)
            except Exception as exc:  # noqa: BLE001 - ray raises many kinds; one line
                where = f" at {self.address}" if self.address else ""
                last = noise[-1].split("] ", 1)[-1] if noise else ""
                reason = " ".join(str(exc).split()) or type(exc).__name__
                raise ValueError(f"cannot start or join Ray{where}: {reason}"
                                 + (f" ({last})" if last else "")) from None
            finally:
                os.chdir(here)
            self._started = True
        self.workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._started:
            self._ray.shutdown()
            self._started = False

    def run(self, texts: dict[str, str], tasks: list[Task],
            progress: Progress | None) -> list[tuple[int, dict]]:
        ray = self._ray
        if ray is None:
            raise RuntimeError("RayExecutor.run outside its with-block")
        remote_chunk = ray.remote(num_cpus=1)(run_chunk)
        texts_ref = ray.put(texts)  # shipped once, shared by every task
        pending = [remote_chunk.remote(texts_ref, chunk)
                   for chunk in _chunks(tasks, self.workers)]
        results: list[tuple[int, dict]] = []
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                part = ray.get(ref)
                results.extend(part)
                if progress:
                    progress(len(part))
        return results


def make_executor(jobs: int = 1, use_ray: bool = False,
                  ray_address: str | None = None) -> LocalExecutor | RayExecutor:
    """A :class:`LocalExecutor` of ``jobs`` processes, or a :class:`RayExecutor`."""
    return RayExecutor(ray_address, jobs) if use_ray else LocalExecutor(jobs)
