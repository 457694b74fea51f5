"""Where the parallel stages run: threads in this process, or a dask.distributed cluster.

A SCHEDULER text picks it: "" = a thread pool here; "local:N" = a LocalCluster of N worker
processes started and stopped by the run; "tcp://host:port" = a running dask scheduler. Both give a
Mapper whose `map(fn, items, monitor)` returns [fn(x) for x in items] in order (`as_done` yields
them as they complete, `map_held` leaves them where they were computed and returns light copies),
reports progress and honours cancellation between results. On a cluster the items go as chunks, a
task each (dask's scheduler costs milliseconds of CPU a task). dask is imported only when a cluster
is asked for."""
from __future__ import annotations

import contextlib
import ctypes
import functools
import importlib
import logging
import os
import re
import sys
import time
import uuid
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator, List, Optional, Sequence, Tuple

from ..errors import InputError, MissingDependencyError
from ..progress import Monitor, as_monitor

log = logging.getLogger(__name__)

RETRIES = 2  # a task whose worker raised is tried again this often (a lost worker's task is rescheduled by dask)
POLL_S = 0.2  # how often cancellation is checked while tasks run
WAIT_S = 60  # how long a cluster may take to have a worker
INSTALL_HINT = ("install dask.distributed: `sudo apt install python3-dask python3-distributed` (Debian/Ubuntu "
                "QGIS) or `python3 -m pip install \"dask[distributed]\"`")
# each worker process runs one task at a time: OpenCV's own thread pool would only oversubscribe
# the cores the other workers use (measured: 7 % less worker CPU for feature extraction)
WORKER_ENV = {"OPENCV_FOR_THREADS_NUM": "1"}
# dask's nannies start workers with MALLOC_TRIM_THRESHOLD_=65536, which stops glibc adapting its
# mmap threshold: every buffer above 128 kB (a SIFT pyramid level, a decoded photo) is then a fresh
# mapping, faulted in page by page (measured: 41,000 page faults and +90 ms system time per 0.6 MP
# feature extraction, 9x the default). Tasks set the thresholds glibc would adapt to (its caps).
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc mallopt() parameters
MMAP_THRESHOLD_BYTES = 32 * 2 ** 20
TRIM_THRESHOLD_BYTES = 2 * MMAP_THRESHOLD_BYTES
# what dask's processes do besides the tasks, made rarer in a LocalCluster (no dashboard to feed): the
# statistical profiler sampling every thread every 10 ms, the system monitor (psutil) every 0.5 s, the
# memory monitor every 0.1 s and the event-loop tick every 20 ms. Measured on 2 idle workers: 0.025 s
# of CPU per second per worker and 0.038 s in this process by default, 0.0035 and 0.008 with these
# (about 5 s of CPU in a 200-photo run of 55 s, a tenth of its work)
QUIET = {"distributed.worker.profile.enabled": False, "distributed.admin.system-monitor.interval": "5s",
         "distributed.worker.memory.monitor-interval": "1s", "distributed.admin.tick.interval": "1s"}
# items per cluster task: each chunk is 1/(CHUNK_SHARE x workers) of the items not yet chunked, so the
# first are big (few tasks: dask's scheduler costs about 3 ms of client CPU a task) and the last small
# (no worker idles while another finishes a big one); at most MAX_CHUNK items (progress, cancellation)
CHUNK_SHARE = 2
MAX_CHUNK = 32
_REMOTE = re.compile(r"^(tcp|tls)://[^\s:/]+:(\d+)$")


@dataclass(frozen=True)
class Scheduler:
    """Where to run: kind "threads" (this process), "local" (`workers` processes) or "remote" (`address`)."""

    kind: str = "threads"
    workers: int = 0
    address: str = ""

    @property
    def distributed(self) -> bool:
        return self.kind != "threads"


def parse_scheduler(text: Optional[str]) -> Scheduler:
    """The Scheduler a SCHEDULER text names; InputError saying the accepted forms otherwise."""
    text = (text or "").strip()
    if not text:
        return Scheduler()
    local = re.fullmatch(r"local:(\d+)", text)
    if local and 1 <= int(local.group(1)) <= 256:
        return Scheduler("local", int(local.group(1)))
    remote = _REMOTE.match(text)
    if remote and 0 < int(remote.group(2)) < 65536:
        return Scheduler("remote", address=text)
    raise InputError(f"scheduler {text!r} is not understood: leave it empty (in-process), give local:N "
                     "(a cluster of N worker processes, 1 to 256) or tcp://host:port (a running dask scheduler)")


class ThreadMapper:
    """`map` over a pool of `workers` threads in this process (numpy/OpenCV release the GIL)."""

    distributed = False

    def __init__(self, workers: int = 1) -> None:
        self.workers = max(1, int(workers))

    def share(self, obj: Any) -> Any:
        """A handle on `obj` to put in items: here, the object itself."""
        return obj

    def scatter(self, objs: Sequence[Any]) -> List[Any]:
        """One handle per object (here, the objects)."""
        return list(objs)

    def gather(self, handles: Sequence[Any]) -> List[Any]:
        """The objects behind `handles` (here, the handles)."""
        return list(handles)

    def map(self, fn: Callable, items: Sequence, monitor: Optional[Monitor] = None) -> List[Any]:
        return _in_order(self.as_done(fn, items, monitor), len(items))

    def map_held(self, fn: Callable, items: Sequence, light: Callable,
                 monitor: Optional[Monitor] = None) -> Tuple[List[Any], List[Any]]:
        """(handles, light copies) of [fn(x) for x in items]: here both are the results (nothing moves)."""
        out = self.map(fn, items, monitor)
        return out, out

    def as_done(self, fn: Callable, items: Sequence, monitor: Optional[Monitor] = None) -> Iterator[Tuple[int, Any]]:
        """(k, fn(items[k])) as each completes; progress and cancellation between results."""
        mon = as_monitor(monitor)
        if self.workers <= 1:
            for k, item in enumerate(items):
                mon.check()
                yield k, fn(item)
                mon.progress((k + 1) / len(items))
            return
        with ThreadPoolExecutor(self.workers) as ex:
            pending = {ex.submit(fn, item): k for k, item in enumerate(items)}
            try:
                while pending:
                    done, _ = wait(pending, timeout=POLL_S, return_when=FIRST_COMPLETED)
                    for fut in done:
                        k = pending.pop(fut)
                        yield k, fut.result()
                    mon.progress(1 - len(pending) / len(items))
                    mon.check()
            finally:
                for fut in pending:
                    fut.cancel()


@functools.lru_cache(maxsize=None)
def tune_allocator() -> bool:
    """Give glibc back its adaptive-cap malloc thresholds in a process started with
    MALLOC_TRIM_THRESHOLD_ set (a dask worker), once per process; True when applied."""
    if "MALLOC_TRIM_THRESHOLD_" not in os.environ or not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:
        return False
    return bool(libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)) and \
        bool(libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))


def chunk_sizes(n: int, workers: int) -> List[int]:
    """How many of `n` items each cluster task runs, in order: guided (see CHUNK_SHARE), sum n."""
    sizes: List[int] = []
    left = n
    while left > 0:
        sizes.append(min(left, MAX_CHUNK, max(1, -(-left // (CHUNK_SHARE * max(1, workers))))))
        left -= sizes[-1]
    return sizes


@dataclass(frozen=True)
class Held:
    """A result left on the cluster: item `k` of the list its chunk's task (a future) returned."""

    chunk: Any
    k: int


@dataclass(frozen=True)
class _Ref:
    """A Held as sent in a task's items: which of the task's chunk arguments holds it, and where."""

    slot: int
    k: int


def _swap(x: Any, fn: Callable) -> Any:
    """x with fn(h) for each Held or _Ref in it, looked for in x and in the lists and tuples x holds."""
    if isinstance(x, (Held, _Ref)):
        return fn(x)
    if type(x) in (list, tuple):
        return type(x)(_swap(v, fn) for v in x)
    return x


def _run_chunk(fn: Callable, items: List[Any], *chunks: List[Any]) -> List[Any]:
    """[fn(x) for x in items] as one cluster task: the worker's allocator tuned first
    (tune_allocator), each _Ref in the items replaced by its result in `chunks`."""
    tune_allocator()
    return [fn(_swap(x, lambda r: chunks[r.slot][r.k])) for x in items]


def _in_order(pairs: Iterator[Tuple[int, Any]], n: int) -> List[Any]:
    """The values of (k, value) pairs arriving in any order, as a list indexed by k."""
    out: List[Any] = [None] * n
    for k, value in pairs:
        out[k] = value
    return out


class DaskMapper:
    """`map` as dask tasks over chunks of the items (chunk_sizes; each task retried RETRIES times),
    results gathered in order; cancellation cancels every task still queued or running."""

    distributed = True

    def __init__(self, client: Any) -> None:
        self.client = client

    @property
    def workers(self) -> int:
        return max(1, len(self.client.scheduler_info().get("workers", {})))

    def share(self, obj: Any) -> Any:
        """A future of `obj` held on every worker, to put in items (sent once, not per task)."""
        return self.client.scatter(obj, broadcast=True, hash=False)

    def scatter(self, objs: Sequence[Any]) -> List[Any]:
        """One future per object, each sent to one worker and moved by dask where a task needs it."""
        return list(self.client.scatter(list(objs), hash=False)) if objs else []

    def gather(self, handles: Sequence[Any]) -> List[Any]:
        """The objects behind `handles` (futures, or Held from map_held), brought here."""
        futures = {}
        for h in handles:
            fut = h.chunk if isinstance(h, Held) else h
            futures[fut.key] = fut
        got = dict(zip(futures, self.client.gather(list(futures.values()))))
        return [got[h.chunk.key][h.k] if isinstance(h, Held) else got[h.key] for h in handles]

    def map(self, fn: Callable, items: Sequence, monitor: Optional[Monitor] = None) -> List[Any]:
        return _in_order(self.as_done(fn, items, monitor), len(items))

    def map_held(self, fn: Callable, items: Sequence, light: Callable,
                 monitor: Optional[Monitor] = None) -> Tuple[List[Any], List[Any]]:
        """(Held handles, light copies) of [fn(x) for x in items]: the results stay on the workers
        (later tasks given their handles fetch them worker to worker); only light(result) comes here.
        A result lost with its worker is recomputed by dask from its task while its handle is held."""
        chunks = self._tasks(fn, list(items))
        handles = [Held(fut, k) for fut, (_, n) in chunks for k in range(n)]
        lights = [(self._submit(light, [Held(fut, k) for k in range(n)]), first) for fut, (first, n) in chunks]
        try:
            return handles, _in_order(self._collect(lights, len(items), monitor), len(items))
        except BaseException:
            self.client.cancel([fut for fut, _ in chunks])
            raise

    def as_done(self, fn: Callable, items: Sequence, monitor: Optional[Monitor] = None) -> Iterator[Tuple[int, Any]]:
        """(k, fn(items[k])) as each chunk's task completes; cancellation or an error cancels every
        task still queued or running."""
        chunks = self._tasks(fn, list(items))
        return self._collect([(fut, first) for fut, (first, _) in chunks], len(items), monitor)

    def _tasks(self, fn: Callable, items: List[Any]) -> List[Tuple[Any, Tuple[int, int]]]:
        """(future, (first item, item count)) of each chunk's task, in order."""
        out, first = [], 0
        for n in chunk_sizes(len(items), self.workers):
            out.append((self._submit(fn, items[first:first + n]), (first, n)))
            first += n
        return out

    def _submit(self, fn: Callable, items: List[Any]) -> Any:
        """The future of [fn(x) for x in items] (_run_chunk), retried RETRIES times and named after fn
        (as the dashboard shows it); the chunks of the Held in the items are its arguments."""
        chunks: dict = {}

        def ref(h: Held) -> _Ref:
            return _Ref(chunks.setdefault(h.chunk.key, (len(chunks), h.chunk))[0], h.k)

        sent = [_swap(x, ref) for x in items]
        name = getattr(fn, "__name__", "task").strip("_") or "task"
        return self.client.submit(_run_chunk, fn, sent, *(fut for _, fut in chunks.values()),
                                  key=f"{name}-{uuid.uuid4().hex}", retries=RETRIES, pure=False)

    def _collect(self, chunks: List[Tuple[Any, int]], total: int, monitor: Optional[Monitor]
                 ) -> Iterator[Tuple[int, Any]]:
        """(k, result) of every item of the chunks (future, first item index) as each completes."""
        from distributed import as_completed

        mon = as_monitor(monitor)
        first = {fut.key: k for fut, k in chunks}
        done = 0
        try:
            ready = as_completed([fut for fut, _ in chunks])
            while not ready.is_empty():
                mon.check()
                if not ready.has_ready():
                    time.sleep(POLL_S)
                    continue
                for fut in ready.next_batch(block=False):
                    for k, value in enumerate(fut.result(), first[fut.key]):
                        yield k, value
                        done += 1
                mon.progress(done / max(1, total))
        finally:
            if done < total:
                self.client.cancel([fut for fut, _ in chunks])


def package_root() -> Tuple[str, Path]:
    """The top package holding this core (e.g. "uavmosaic") and the folder it sits in: what a
    worker needs on its PYTHONPATH to unpickle the tasks."""
    top = __name__.split(".")[0]
    return top, Path(list(sys.modules[top].__path__)[0]).parent


def worker_python() -> str:
    """The Python interpreter for worker processes: this one when sys.executable is it (a Python
    under this interpreter's prefix); inside an embedding program (QGIS, qgis_process, whose
    sys.executable is the program itself or whatever `python3` PATH finds first) the python3.X
    of the prefix the embedded interpreter runs from."""
    exe = Path(sys.executable or "")
    prefixes = {Path(sys.prefix), Path(sys.exec_prefix)}
    if exe.name.lower().startswith("python") and exe.is_file() and any(p in exe.parents for p in prefixes):
        return str(exe)
    version = f"{sys.version_info[0]}.{sys.version_info[1]}"
    base = Path(sys.exec_prefix)
    for candidate in (base / "bin" / f"python{version}", base / "python.exe", base / "bin" / f"python{version[0]}"):
        if candidate.is_file():
            return str(candidate)
    raise MissingDependencyError(f"no Python interpreter found for the dask workers (this program is {exe}; "
                                 f"looked in {base})")


def _import_distributed():
    try:
        import distributed
    except ImportError as exc:
        raise MissingDependencyError(f"SCHEDULER needs dask.distributed, which is not installed ({exc}); "
                                     + INSTALL_HINT) from None
    return distributed


def importable(module: str) -> str:
    """Imports `module` (on a worker) and returns where from: the probe of a cluster's workers."""
    return str(getattr(importlib.import_module(module), "__file__", module))


@contextlib.contextmanager
def _spawn_executable(python: str) -> Iterator[None]:
    """multiprocessing spawns the LocalCluster's worker processes with `python` meanwhile."""
    import multiprocessing.spawn as spawn

    before = spawn.get_executable()
    spawn.set_executable(python)
    try:
        yield
    finally:
        spawn.set_executable(before)


@contextlib.contextmanager
def _environ_kept() -> Iterator[None]:
    """This process's environment as it was, on exit: dask's nannies write their workers' variables
    (MALLOC_TRIM_THRESHOLD_, OMP_NUM_THREADS...) into it, and QGIS would hand them to every program
    it starts afterwards."""
    before = dict(os.environ)
    try:
        yield
    finally:
        for key in [k for k in os.environ if k not in before]:
            del os.environ[key]
        os.environ.update({k: v for k, v in before.items() if os.environ.get(k) != v})


@contextlib.contextmanager
def _forkserver(env: dict) -> Iterator[dict]:
    """The dask config that has a LocalCluster's workers forked from one server process, which
    imported distributed and this core once (measured: about 1.9 s of CPU per spawned worker);
    the server is started here (an interpreter run by spawn's executable, never this process
    forked) with the workers' environment (`env` and the nannies' pre-spawn variables, read before
    numpy and OpenCV are imported), and stopped on exit. {} (spawn, as dask does by default) where
    there is no forkserver (Windows) or one already runs in this process (its modules and
    environment are not ours), and where this Python's forkserver lacks the private parts used here."""
    import multiprocessing

    import dask
    import distributed.utils

    if "forkserver" not in multiprocessing.get_all_start_methods():
        yield {}
        return
    from multiprocessing import forkserver

    server = getattr(forkserver, "_forkserver", None)  # multiprocessing's own server: private, so looked up
    if server is None or not hasattr(server, "_stop") or getattr(server, "_forkserver_pid", 0) is not None:
        yield {}
        return
    # what a worker imports anyway; distributed's own list (pandas, imported here to name it) is
    # kept from replacing it
    multiprocessing.get_context("forkserver").set_forkserver_preload(
        ["distributed", f"{package_root()[0]}.core.mosaic.pipeline"])
    distributed.utils._forkserver_preload_set = True
    pre_spawn = {k: os.environ.get(k, str(v)) for k, v in dask.config.get("distributed.nanny.pre-spawn-environ").items()
                 if v is not None}
    with _environ_kept():
        os.environ.update({**pre_spawn, **env})
        forkserver.ensure_running()
    try:
        yield {"distributed.worker.multiprocessing-method": "forkserver"}
    finally:
        server._stop()


@contextlib.contextmanager
def _local_client(n: int) -> Iterator[Any]:
    distributed = _import_distributed()
    import dask

    _, folder = package_root()
    path = os.pathsep.join([str(folder)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])
    env = {"PYTHONPATH": path, **WORKER_ENV}
    with _environ_kept(), _spawn_executable(worker_python()), _forkserver(env) as method, \
            dask.config.set({**QUIET, **method}), \
            distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                     env=env, silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        log.info("dask LocalCluster of %d worker processes (%s) at %s", n, worker_python(), cluster.scheduler_address)
        yield client


@contextlib.contextmanager
def _remote_client(address: str) -> Iterator[Any]:
    distributed = _import_distributed()
    try:
        client = distributed.Client(address, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise InputError(f"no dask scheduler answers at {address} ({exc})") from None
    with client:
        yield client


def _check_workers(client: Any, address: str) -> None:
    """InputError unless the cluster has workers that can import this core."""
    top, folder = package_root()
    try:
        client.wait_for_workers(1, timeout=WAIT_S)
    except (TimeoutError, OSError) as exc:
        raise InputError(f"no dask worker joined {address} within {WAIT_S} s ({exc}); the log of the "
                         "workers says why") from None
    try:
        client.submit(importable, f"{top}.core.mosaic.cluster", pure=False).result(timeout=60)
    except ImportError as exc:
        raise InputError(f"the workers of {address} cannot import {top} ({exc}): start them with the plugin's "
                         f"parent folder on PYTHONPATH, e.g. PYTHONPATH={folder} dask worker {address}") from None


@contextlib.contextmanager
def open_mapper(scheduler: Scheduler, workers: int = 1) -> Iterator[Any]:
    """The Mapper of `scheduler` for the run; a LocalCluster is started here and closed on exit
    (also on errors and cancellation)."""
    if not scheduler.distributed:
        yield ThreadMapper(workers)
        return
    opener = _local_client(scheduler.workers) if scheduler.kind == "local" else _remote_client(scheduler.address)
    with opener as client:
        _check_workers(client, scheduler.address or f"local:{scheduler.workers}")
        yield DaskMapper(client)
