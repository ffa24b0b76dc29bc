"""Run a study chunk by chunk, writing one Parquet file per chunk atomically; its status and results.

Re-running the same command resumes: the results folder is verified first
(:func:`~smoothride.studies.store.prepare`), and only the chunks that are missing, damaged or not
listed are computed, in this process or on a Dask cluster (:mod:`smoothride.parallel`).  A chunk
is written whole, by rename, or not at all; the manifest too, at most once every
:data:`MANIFEST_SECONDS` while a run lasts and when it ends however it ends (a killed run's last
chunks not yet listed are computed again: at most that long of work).  A lock keeps two sweeps off
one folder (:func:`~smoothride.studies.lock.locked`).  Only chunks the manifest lists are results:
other files in ``chunks/`` are ignored (:func:`read_results`).
"""

from __future__ import annotations

import functools
import io
import json
import time
import warnings
from collections.abc import Callable
from pathlib import Path

from smoothride.errors import ConfigError
from smoothride.parallel import Executor, InProcess
from smoothride.studies import store
from smoothride.studies.cases import compute_chunk, job
from smoothride.studies.lock import locked
from smoothride.studies.spec import Study

#: the least time between two writes of the manifest during a run [s]: rewriting it after every
#: chunk cost O(chunks^2) (10^7 cases in chunks of 5000: 2000 writes of up to 460 KB, 16 s of JSON)
MANIFEST_SECONDS = 1.0


def _chunk_bytes(study: Study, digest: str, index: int, frame, units: dict[str, str]) -> bytes:
    """The Parquet file of one chunk: the frame, each field's unit, the study's hash and case range."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=False)
    fields = [f.with_metadata({b"unit": units.get(f.name, "").encode()}) for f in table.schema]
    lo, hi = store.case_range(study, index)
    meta = {"study": digest, "chunk": index, "cases": [lo, hi], "units": units}
    metadata = {**(table.schema.metadata or {}), store.METADATA_KEY: json.dumps(meta).encode()}
    schema = pa.schema(fields, metadata=metadata)
    buffer = io.BytesIO()
    pq.write_table(pa.Table.from_arrays(table.columns, schema=schema), buffer)
    return buffer.getvalue()


def run(study: Study, out: Path, executor: Executor | None = None,
        progress: Callable[[int, int], None] | None = None) -> int:
    """Compute every missing, damaged or unlisted chunk of ``study`` into ``out``.

    Parameters
    ----------
    study : Study
        The study.
    out : Path
        The results folder (made if missing; locked while the run lasts).
    executor : Executor or None
        Where chunks run (:mod:`smoothride.parallel`; default: in this process).  Started only if a
        chunk is missing.
    progress : callable or None
        ``progress(chunk_index, n_cases_in_chunk)``, called after each chunk is written.

    Returns
    -------
    int
        How many chunks were computed.
    """
    out = Path(out)
    with locked(out):
        manifest, entries, missing = store.prepared(study, out)
        if not missing:
            return 0
        executor = executor or InProcess()
        executor.start()
        units, digest = manifest["units"], manifest["hash"]
        done, listed, written = 0, 0, time.monotonic()
        try:
            for i, frame in executor.map(functools.partial(compute_chunk, job(study)), missing):
                index = missing[i]
                data = _chunk_bytes(study, digest, index, frame, units)
                store.write_bytes_atomic(data, store.chunk_path(out, index))
                entries[index] = store.entry(study, index, data)
                done += 1
                if time.monotonic() - written >= MANIFEST_SECONDS:
                    store.write_manifest(out, manifest, entries)
                    listed, written = done, time.monotonic()
                if progress is not None:
                    progress(index, len(frame))
        finally:  # the end, an error or an interruption: every chunk written is listed
            if done > listed:
                store.write_manifest(out, manifest, entries)
    return done


def cases_to_run(study: Study, out: Path) -> tuple[int, int]:
    """``(cases, chunks)`` still to compute for ``study`` in ``out`` (the folder is prepared first).

    Parameters
    ----------
    study : Study
        The study.
    out : Path
        The results folder.

    Returns
    -------
    tuple of int
        The cases and the chunks to compute.
    """
    missing = store.prepare(study, out)
    return sum(len(study.chunk(i)[0]) for i in missing), len(missing)


def status_line(st: dict) -> str:
    """One line of a :func:`status`: chunks and cases done, cases not ok, damage, the study's hash.

    Parameters
    ----------
    st : dict
        What :func:`status` returns.

    Returns
    -------
    str
        The line.
    """
    extra = ""
    if st["chunks_damaged"]:
        extra += f", {st['chunks_damaged']} chunks damaged or missing (a rerun recomputes them)"
    if st["files_ignored"]:
        extra += f", {st['files_ignored']} files in chunks/ ignored (not listed)"
    return (f"{st['chunks_done']}/{st['n_chunks']} chunks, {st['cases_done']}/{st['n_cases']} cases done, "
            f"{st['cases_not_ok']} not ok{extra} (study {st['hash'][:12]})")


def units_line(st: dict) -> str:
    """The columns' units of a :func:`status`, as one line: ``units: name [unit], ...``.

    Parameters
    ----------
    st : dict
        What :func:`status` returns.

    Returns
    -------
    str
        The line (columns without a unit are left out).
    """
    return "units: " + ", ".join(f"{name} [{unit}]" for name, unit in st["units"].items() if unit)


def _manifest_or_refuse(out: Path) -> dict:
    try:
        return store.read_manifest(out)
    except store.Unreadable as exc:
        if str(exc) == "missing":
            raise ConfigError(f"{out} is not a study results folder (no {store.MANIFEST})") from None
        raise ConfigError(f"{out / store.MANIFEST} cannot be read ({exc}); run the sweep again to rebuild it "
                          f"from the verified chunks") from None


def status(out: Path) -> dict:
    """Progress of the study in ``out``, from its verified chunks; changes nothing.

    Parameters
    ----------
    out : Path
        The results folder.

    Returns
    -------
    dict
        ``chunks_done``, ``n_chunks``, ``cases_done``, ``n_cases``, ``cases_not_ok``,
        ``chunks_damaged`` (listed but missing or not the recorded bytes), ``files_ignored``
        (other files in ``chunks/``), ``hash`` and ``units`` (column -> unit).

    Raises
    ------
    ConfigError
        If ``out`` has no manifest or its manifest cannot be read.
    """
    out = Path(out)
    m = _manifest_or_refuse(out)
    frame, done, damaged = _verified_frame(out, m, columns=["status"])
    listed = {store.chunk_path(out, i).name for i in done}
    ignored = [f for f in (out / "chunks").glob("*")
               if f.name not in listed and not store.TEMPORARY.fullmatch(f.name)]
    return {"chunks_done": len(done), "n_chunks": m["n_chunks"], "cases_done": len(frame),
            "n_cases": m["n_cases"], "cases_not_ok": int((frame["status"] != "ok").sum()),
            "chunks_damaged": len(damaged), "files_ignored": len(ignored), "hash": m["hash"],
            "units": m["units"]}


def _verified_frame(out: Path, manifest: dict, columns: list[str] | None = None):
    """``(frame of the verified chunks, their indices, the damaged ones' indices)``."""
    import pandas as pd

    frames, done, damaged = [], [], []
    for index, _, data in store.verified(out, manifest):
        if data is None:
            damaged.append(index)
        else:
            done.append(index)
            frames.append(pd.read_parquet(io.BytesIO(data), columns=columns))
    if not frames:
        names = columns if columns is not None else list(manifest["units"])
        return pd.DataFrame({n: [] for n in names}), done, damaged
    return pd.concat(frames, ignore_index=True), done, damaged


def read_results(out: Path):
    """The verified results of the study in the folder ``out``, one row per case, sorted by case.

    Only the chunks the manifest lists, whose bytes are the ones recorded, are read: stray files
    in ``chunks/`` are ignored, and a damaged or missing chunk is left out with a warning.  The
    columns' units are ``status(out)["units"]`` (also in each file's Parquet schema metadata).

    Without smoothride, a glob that matches only the chunk files (not a copy such as
    ``chunk-000001 (1).parquet`` or ``chunk-000001.parquet.bak``) reads the same rows, unverified
    (:data:`~smoothride.studies.store.CHUNK_GLOB`)::

        files = sorted(glob.glob("OUT/chunks/chunk-[0-9][0-9][0-9][0-9][0-9][0-9].parquet"))
        pandas.concat(map(pandas.read_parquet, files), ignore_index=True)
        duckdb.sql("FROM 'OUT/chunks/chunk-[0-9][0-9][0-9][0-9][0-9][0-9].parquet' ORDER BY \"case\"")

    Parameters
    ----------
    out : str or Path
        The results folder.

    Returns
    -------
    pandas.DataFrame
        ``case``, the varied parameters, the metrics, ``status`` and ``message`` (SI units).

    Raises
    ------
    ConfigError
        If ``out`` is not a results folder, its manifest cannot be read, or no chunk is verified.
    """
    out = Path(out)
    m = _manifest_or_refuse(out)
    frame, _, damaged = _verified_frame(out, m)
    if damaged:
        warnings.warn(f"{out}: {len(damaged)} chunks are missing or damaged and left out (first: "
                      f"{store.chunk_path(out, damaged[0]).name}); rerun the sweep to recompute them", stacklevel=2)
    if frame.empty:
        raise ConfigError(f"{out}: no results yet")
    return frame.sort_values("case", ignore_index=True)
