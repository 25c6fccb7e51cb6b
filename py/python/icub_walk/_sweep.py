"""Sweeps and Monte Carlo studies: :func:`sweep` and :func:`replay`.

The simulations run in Rust (``icub_sim::study::sweep``, GIL released). Without an
executor one native call runs every sample on a rayon pool (in consecutive
chunks of rows when progress is reported); with any
:class:`concurrent.futures.Executor` (a local ``ProcessPoolExecutor``), a Dask
``distributed.Client`` (or its ``get_executor()``) or any object whose
``submit`` returns future-like objects, the samples go out in chunks of
indices, each chunk a call of the picklable :func:`run_chunk` that carries only
the spec's JSON text, so the same code runs on a laptop or a cluster. Results
do not depend on how the samples are split: sample ``i``'s random draws and
perturbation seed come from the spec's seed and ``i`` alone.
"""

from __future__ import annotations

import json
import math
import operator
import os
import queue
import sys
import time
import warnings
from collections.abc import Mapping, Sequence
from concurrent.futures import BrokenExecutor, Executor, ProcessPoolExecutor
from pathlib import Path
from typing import Any, Callable, Optional, Union

import numpy as np

from . import _native

__all__ = ["SweepSpecLike", "builtin_sweeps", "replay", "run_chunk", "sweep", "sweep_spec"]

#: A sweep: a dict with the layout of the sweep TOML, a path to a sweep TOML
#: file, or the name of a built-in study (:func:`builtin_sweeps`).
SweepSpecLike = Union[Mapping[str, Any], str, "os.PathLike[str]"]

#: Columns that hold ints (the others of the metrics hold floats, NaN = missing).
_INT_COLUMNS = ("index", "steps", "saturated_samples")
_STR_COLUMNS = ("outcome", "message")


def builtin_sweeps() -> list[str]:
    """The names of the built-in studies (e.g. ``robustness_static_walk_lqr``)."""
    return [name for name, _ in _native.builtin_sweeps()]


def _resolve(spec: SweepSpecLike, base_dir: Union[str, os.PathLike[str], None]) -> tuple[str, Optional[str]]:
    """The spec as JSON text and the folder its relative ``base`` starts from."""
    if isinstance(spec, Mapping):
        try:
            text = json.dumps(spec, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise TypeError(f"sweep spec: not JSON-serialisable: {e}") from None
        return text, (os.fspath(base_dir) if base_dir is not None else None)
    if not isinstance(spec, (str, os.PathLike)):
        raise TypeError(f"sweep spec: expected a dict, a path or a built-in name, got {type(spec).__name__}")
    path = Path(os.fspath(spec))
    builtin = dict(_native.builtin_sweeps())
    if not path.exists() and str(spec) in builtin:
        return _native.sweep_from_toml(builtin[str(spec)], str(spec)), (
            os.fspath(base_dir) if base_dir is not None else None
        )
    try:
        toml_text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise OSError(
            f"sweep `{spec}`: cannot read it ({e.strerror or e}); built-in studies: {', '.join(builtin)}"
        ) from None
    folder = os.fspath(base_dir) if base_dir is not None else str(path.resolve().parent)
    return _native.sweep_from_toml(toml_text, str(path)), folder


def sweep_spec(spec: SweepSpecLike) -> dict[str, Any]:
    """A sweep (dict, TOML path or built-in name) as a dict with every default
    filled in: edit it (e.g. ``samples``) and pass it to :func:`sweep`.

    A relative ``base`` path of a TOML file stays relative to that file's folder:
    pass ``base_dir`` to :func:`sweep` when running the dict elsewhere.
    """
    text, folder = _resolve(spec, None)
    _native.sweep_count(text, folder)  # validates it (fields, distributions, base scenario)
    out: dict[str, Any] = json.loads(text)
    return out


def run_chunk(
    spec_json: str, base_dir: Optional[str], indices: Sequence[int], threads: Optional[int] = 1, attempt: int = 0
) -> dict[str, list[Any]]:
    """Runs the samples ``indices`` of a sweep (JSON text) and returns their
    columns (``_native.sweep_run``). The unit of work :func:`sweep` sends to an
    executor; a module-level function, so any pickler sends it by name.

    ``attempt`` is not used: it makes a retried chunk a new task for executors
    that cache results by their arguments (Dask's ``pure`` tasks).
    """
    del attempt
    return _native.sweep_run(spec_json, base_dir, list(indices), threads)


def _column(name: str, values: list[Any]) -> np.ndarray:
    if name in _STR_COLUMNS:
        return np.array(values, dtype=object)
    if name in _INT_COLUMNS:
        return np.array(values, dtype=np.int64)
    if name == "seed":
        return np.array(values, dtype=np.uint64)
    if values and all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    if values and all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        try:
            return np.array(values, dtype=np.int64)
        except OverflowError:
            return np.array(values, dtype=object)
    if values and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=np.float64)
    if not values:
        return np.array([], dtype=np.float64)
    return np.array(values + [None], dtype=object)[:-1]  # strings, lists, mixed: one object per row


def _pandas() -> Any:
    try:
        import pandas  # noqa: PLC0415 (optional dependency)
    except ImportError:
        return None
    return pandas


def _table(columns: Mapping[str, list[Any]], use_pandas: Optional[bool] = None) -> Any:
    arrays = {k: _column(k, v) for k, v in columns.items()}
    pd = _pandas() if use_pandas is not False else None
    if use_pandas and pd is None:
        raise ImportError("pandas is not installed")
    if pd is None:
        return arrays
    return pd.DataFrame(arrays)


def _concat(parts: Sequence[Mapping[str, list[Any]]]) -> dict[str, list[Any]]:
    out: dict[str, list[Any]] = {}
    for p in parts:
        for k, v in p.items():
            out.setdefault(k, []).extend(v)
    return out


# --- Progress -----------------------------------------------------------------------

#: Seconds between two progress lines when stderr is neither a terminal nor a
#: notebook (a log file, CI): one line each, not a bar redrawn in place.
_LINE_EVERY_S = 5.0
#: Seconds between two redraws of the bar on a terminal or in a notebook.
_REDRAW_EVERY_S = 0.1
#: Target wall time of one native call when the native path reports progress.
_NATIVE_CHUNK_S = 0.5

ProgressLike = Union[bool, Callable[[int, int], None], None]


def _duration(seconds: float) -> str:
    """``0.4 s``, ``35 s``, ``2 min 05 s``, ``3 h 07 min`` (as the CLI writes them)."""
    if seconds < 10:
        return f"{seconds:.1f} s"
    if seconds < 120:
        return f"{seconds:.0f} s"
    s = int(round(seconds))
    if s < 7200:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


def _progress_text(label: str, done: int, total: int, elapsed: float) -> str:
    if done >= total:
        return f"{label}: {done}/{total} samples in {_duration(elapsed)}"
    left = f", ~{_duration(elapsed / done * (total - done))} left" if done else ""
    return f"{label}: {done}/{total} samples, {_duration(elapsed)} elapsed{left}"


def _redraws_in_place(stream: Any) -> bool:
    """A terminal or a Jupyter/IPython kernel's stream: '\\r' redraws the line."""
    if type(stream).__module__.split(".")[0] == "ipykernel":
        return True
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


class _TextBar:
    """``progress=True``: progress on ``sys.stderr``, no dependency. On a terminal or in
    a notebook one line with a bar, redrawn in place; elsewhere (a file, a pipe, a
    captured stream) a plain line every :data:`_LINE_EVERY_S` seconds. The complete
    line (``done == total``) is always written."""

    def __init__(self, label: str, stream: Any = None) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.label = label
        self.in_place = _redraws_in_place(self.stream)
        self.started = time.monotonic()
        # In place: drawn at once; lines: the first after _LINE_EVERY_S (a short sweep writes one line).
        self.last = -math.inf if self.in_place else self.started
        self.width = 0  # length of the line now shown (in place)
        self.open = False  # a line is shown in place without its newline

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        final = done >= total
        if not final and now - self.last < (_REDRAW_EVERY_S if self.in_place else _LINE_EVERY_S):
            return
        self.last = now
        text = _progress_text(self.label, done, total, now - self.started)
        if self.in_place:
            filled = 30 * done // max(total, 1)
            text = f"[{'#' * filled}{'.' * (30 - filled)}] {text}"
            self.stream.write("\r" + text.ljust(self.width) + ("\n" if final else ""))
            self.width, self.open = len(text), not final
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        """Ends a line left open in place (the sweep stopped with an exception)."""
        if self.open:
            self.stream.write("\n")
            self.stream.flush()
            self.open = False


def _reporter(progress: ProgressLike, spec_json: str) -> Optional[Callable[[int, int], None]]:
    if progress is None or progress is False:
        return None
    if progress is True:
        return _TextBar(f"sweep {json.loads(spec_json).get('name', '')}")
    return progress


def _run_native_in_chunks(
    spec_json: str,
    base_dir: Optional[str],
    idx: list[int],
    threads: Optional[int],
    report: Callable[[int, int], None],
) -> list[Mapping[str, list[Any]]]:
    """The native path with progress: consecutive native calls (each on a rayon pool of
    ``threads``) over consecutive slices of ``idx``, ``report(done, total)`` after each.
    The first call has one sample per thread; each next one about
    :data:`_NATIVE_CHUNK_S` seconds of work at the rate measured so far (at most 4
    times the last). Rows do not depend on the slicing, and the slices keep the order."""
    width = threads if threads is not None else (os.cpu_count() or 1)
    parts: list[Mapping[str, list[Any]]] = []
    pos, k, spent = 0, width, 0.0
    while pos < len(idx):
        chunk = idx[pos : pos + k]
        t0 = time.perf_counter()
        parts.append(_native.sweep_run(spec_json, base_dir, chunk, threads))
        spent += time.perf_counter() - t0
        pos += len(chunk)
        report(pos, len(idx))
        rate = pos / max(spent, 1e-9)  # samples per second so far
        k = max(width, min(4 * len(chunk), int(rate * _NATIVE_CHUNK_S)))
        k = -(-k // width) * width  # whole rounds of the threads
    return parts


# --- Executors ----------------------------------------------------------------------

#: What ``executor=`` takes, for the error message.
_EXECUTORS = (
    "None (the rayon pool; threads=N sets its size), a concurrent.futures.Executor "
    "(ProcessPoolExecutor, ThreadPoolExecutor, a Dask client.get_executor()), a Dask "
    "distributed.Client, or any object whose submit(fn, *args) returns a future with "
    "result() and add_done_callback()"
)


def _is_dask_client(executor: Any) -> bool:
    """A ``distributed.Client`` (distributed is then imported already: never imported here)."""
    distributed = sys.modules.get("distributed")
    client = getattr(distributed, "Client", None)
    return isinstance(client, type) and isinstance(executor, client)


def _check_executor(executor: Any) -> None:
    if isinstance(executor, type):
        raise TypeError(f"executor: got the class {executor.__name__}, not an instance of it; expected {_EXECUTORS}")
    if not callable(getattr(executor, "submit", None)):
        hint = " (for N local threads pass threads=N)" if isinstance(executor, int) else ""
        raise TypeError(f"executor: expected {_EXECUTORS}; got {type(executor).__name__}{hint}")


class _Completions:
    """The futures of one sweep, handed back as each finishes. A Dask ``Client``'s
    futures through ``distributed.as_completed`` (``concurrent.futures.wait`` does not
    take them); any other future through its ``add_done_callback``."""

    def __init__(self, executor: Any) -> None:
        self.dask = _is_dask_client(executor)
        if self.dask:
            self.ac = sys.modules["distributed"].as_completed(loop=executor.loop)
        self.finished: queue.SimpleQueue[Any] = queue.SimpleQueue()

    def add(self, fut: Any) -> None:
        if self.dask:
            self.ac.add(fut)
            return
        if not (callable(getattr(fut, "add_done_callback", None)) and callable(getattr(fut, "result", None))):
            raise TypeError(f"executor: submit returned a {type(fut).__name__}, not a future; expected {_EXECUTORS}")
        fut.add_done_callback(self.finished.put)

    def next(self) -> Any:
        return next(self.ac) if self.dask else self.finished.get()


def _replacement(executor: Any) -> Optional[Executor]:
    """A fresh pool like a broken ``ProcessPoolExecutor`` (same size and start
    method), or None for other executors (Dask reschedules tasks itself)."""
    if not isinstance(executor, ProcessPoolExecutor):
        return None
    return ProcessPoolExecutor(
        max_workers=getattr(executor, "_max_workers", None),
        mp_context=getattr(executor, "_mp_context", None),
    )


def _run_chunks(
    executor: Any,
    chunk_fn: Callable[..., Mapping[str, list[Any]]],
    spec_json: str,
    base_dir: Optional[str],
    chunks: list[list[int]],
    threads: Optional[int],
    retries: int,
    progress: Optional[Callable[[int, int], None]],
) -> list[Mapping[str, list[Any]]]:
    """Submits every chunk, resubmits one whose future raises (up to ``retries``
    times), and returns the chunks' columns in chunk order. A chunk that still
    fails becomes ``lost`` rows (with a warning), so the sweep goes on."""
    results: list[Optional[Mapping[str, list[Any]]]] = [None] * len(chunks)
    # Keyed by id: any future-like object will do, hashable or not.
    pending: dict[int, tuple[Any, int, int, Any]] = {}
    completions = _Completions(executor)
    current = executor
    owned: list[Executor] = []
    total = sum(len(c) for c in chunks)
    done_samples = 0
    lost: list[tuple[int, BaseException]] = []

    def submit(cid: int, attempt: int) -> None:
        nonlocal current
        for _ in range(2):
            try:
                fut = current.submit(chunk_fn, spec_json, base_dir, chunks[cid], threads, attempt)
            except BrokenExecutor:
                fresh = _replacement(current)
                if fresh is None:
                    raise
                owned.append(fresh)
                current = fresh
                continue
            pending[id(fut)] = (fut, cid, attempt, current)
            completions.add(fut)
            return

    try:
        for cid in range(len(chunks)):
            submit(cid, 0)
        while pending:
            fut, cid, attempt, used = pending.pop(id(completions.next()))
            try:
                results[cid] = fut.result()
            except Exception as e:  # the worker died or the call failed: retry the chunk
                if isinstance(e, BrokenExecutor) and used is current:
                    fresh = _replacement(current)
                    if fresh is not None:
                        owned.append(fresh)
                        current = fresh
                if attempt < retries:
                    try:
                        submit(cid, attempt + 1)
                        continue
                    except Exception as again:  # the executor takes no more work
                        e = again
                lost.append((cid, e))
                results[cid] = _native.sweep_lost_rows(
                    spec_json, chunks[cid], f"chunk failed {attempt + 1} times: {type(e).__name__}: {e}"
                )
            done_samples += len(chunks[cid])
            if progress is not None:
                progress(done_samples, total)
    finally:
        for fut, *_ in pending.values():
            cancel = getattr(fut, "cancel", None)
            if callable(cancel):
                cancel()
        for ex in owned:
            ex.shutdown(wait=True, cancel_futures=True)
    if lost:
        n = sum(len(chunks[c]) for c, _ in lost)
        warnings.warn(
            f"sweep: {n} samples lost ({len(lost)} chunks failed {retries + 1} times; "
            f"first: {type(lost[0][1]).__name__}: {lost[0][1]}); they are rows with outcome 'lost'",
            RuntimeWarning,
            stacklevel=3,
        )
    return [r for r in results if r is not None]


def sweep(
    spec: SweepSpecLike,
    executor: Any = None,
    *,
    chunk_size: Optional[int] = None,
    retries: int = 2,
    threads: Optional[int] = None,
    indices: Optional[Sequence[int]] = None,
    base_dir: Union[str, os.PathLike[str], None] = None,
    progress: ProgressLike = None,
    table: Optional[bool] = None,
    _chunk_fn: Callable[..., Mapping[str, list[Any]]] = run_chunk,
) -> Any:
    """Runs a sweep or Monte Carlo study; returns one row per sample.

    ``spec``: a dict with the layout of the sweep TOML (``name``, ``base``,
    ``seed``, ``samples``, ``grid``, ``random``; see docs/sweeps.md), a path to a
    sweep TOML file (a relative ``base`` starts from the file's folder), or the
    name of a built-in study (:func:`builtin_sweeps`). ``base_dir`` overrides
    the folder a relative ``base`` path starts from.

    ``executor``: None runs every sample natively on ``threads`` threads (None:
    one per core). Otherwise a :class:`concurrent.futures.Executor`, a Dask
    ``distributed.Client`` (or its ``get_executor()``), or any object whose
    ``submit(fn, *args)`` returns futures with ``result()`` and
    ``add_done_callback()``; anything else is a ``TypeError``. The samples are
    split into chunks of ``chunk_size`` indices (default: about 64 chunks),
    each chunk is submitted as :func:`run_chunk` on ``threads`` threads
    (default 1: the executor's workers are the parallelism) and the chunks are
    gathered in index order. A chunk whose future raises (a worker that died:
    ``BrokenProcessPool``, Dask's ``KilledWorker``; any exception) is submitted
    again, up to ``retries`` times; a broken ``ProcessPoolExecutor`` cannot
    take work any more, so the retries go to a fresh pool of the same size
    (shut down at the end; the caller's pool stays broken). Samples of a chunk
    that still fails are rows with outcome ``lost`` and a ``RuntimeWarning``
    says so.

    ``indices``: run only these samples (e.g. the lost ones again).
    ``progress``: None or False, silent; True, a progress line on stderr (a bar
    redrawn in place on a terminal or in a notebook, a plain line every 5 s
    otherwise, and the complete line at the end); a callable, called as
    ``progress(done, total)`` (samples) after each chunk. On the native path
    progress runs the samples in consecutive native calls of about 0.5 s each
    (same rows, same order).

    Returns a pandas ``DataFrame`` if pandas is installed (``table=False``: a
    dict of numpy arrays, ``table=True``: a DataFrame or ImportError). Columns,
    as in the CLI's CSV: ``index``, ``seed`` (uint64), the varied fields by path
    (e.g. ``perturbation.mass_scale``), ``outcome`` (``completed``, ``fell``,
    ..., ``error`` when the sample's scenario cannot run, ``lost``),
    ``steps``, ``duration_s``, ``distance_m``, ``rms_error_rad`` (over all
    joints), ``rms_error_<joint>_rad``, ``max_error_rad``, ``peak_torque_ratio``
    (largest peak command / limit), ``saturated_samples``,
    ``min_balance_margin_m``, ``last_period_rms_rad`` (NaN when missing) and
    ``message``. Strings are object arrays. A sample that falls or errors is a
    row; it does not stop the sweep. :func:`replay` rebuilds any row's scenario.

    Raises :class:`ScenarioError` (a ``ValueError``) naming the field for a bad
    spec or base scenario, ``ValueError`` for a bad index, ``threads`` or
    ``chunk_size``, ``TypeError`` for an executor or ``progress`` it cannot
    use, ``OSError`` for an unreadable file.
    """
    # Every option is checked, also those the chosen path does not use.
    if chunk_size is not None and operator.index(chunk_size) < 1:
        raise ValueError(f"chunk_size: at least 1 (or None), got {chunk_size}")
    if operator.index(retries) < 0:
        raise ValueError(f"retries: at least 0, got {retries}")
    if progress is not None and not isinstance(progress, bool) and not callable(progress):
        raise TypeError(
            f"progress: expected None, True, False or a callable(done, total), got {type(progress).__name__}"
        )
    if table is not None and not isinstance(table, bool):
        raise TypeError(f"table: expected None, True or False, got {type(table).__name__}")
    if executor is not None:
        _check_executor(executor)
    spec_json, folder = _resolve(spec, base_dir)
    n = _native.sweep_count(spec_json, folder)
    idx = list(range(n)) if indices is None else [operator.index(i) for i in indices]
    bad = [i for i in idx if not 0 <= i < n]
    if bad:
        raise ValueError(f"sweep: sample index {bad[0]} is outside the {n} samples")
    if threads is not None and threads < 1:
        raise ValueError(f"threads: at least 1 (or None), got {threads}")
    if not idx:
        return _table(_native.sweep_run(spec_json, folder, [], 1), table)
    report = _reporter(progress, spec_json)
    try:
        if executor is None:
            if report is None:
                return _table(_native.sweep_run(spec_json, folder, idx, threads), table)
            return _table(_concat(_run_native_in_chunks(spec_json, folder, idx, threads, report)), table)
        size = max(1, math.ceil(len(idx) / 64)) if chunk_size is None else chunk_size
        chunks = [idx[i : i + size] for i in range(0, len(idx), size)]
        parts = _run_chunks(
            executor, _chunk_fn, spec_json, folder, chunks, 1 if threads is None else threads, retries, report
        )
        return _table(_concat(parts), table)
    finally:
        if isinstance(report, _TextBar):
            report.close()


def replay(spec: SweepSpecLike, index: int, *, base_dir: Union[str, os.PathLike[str], None] = None) -> dict[str, Any]:
    """The scenario of sample ``index`` as a dict: the base scenario with the
    sample's values and, unless the sweep sets it, ``perturbation.seed`` = the
    sample's recorded ``seed``. ``simulate(replay(spec, i))`` reruns the sample
    exactly (same metrics as its row), with the full record to plot.

    A base scenario loaded from a file whose own relative paths (e.g. a gait
    file) start from its folder: run the dict from that folder.
    """
    spec_json, folder = _resolve(spec, base_dir)
    out: dict[str, Any] = json.loads(_native.sweep_sample_scenario(spec_json, folder, operator.index(index)))
    return out
