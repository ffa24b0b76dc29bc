"""The results folder of a study: its manifest, its chunk files, and what of them is verified.

A results folder holds ``manifest.json`` and ``chunks/chunk-NNNNNN.parquet``.  The manifest
records the study, its hash (:attr:`~smoothride.studies.spec.Study.digest`: the definition, the
content of every file it names, the package and kernel versions), every column's unit, and for
each chunk written its case range, row count and the SHA-256 of its bytes.  Each chunk carries
the study's hash, its case range and the units in its Parquet schema metadata too.

Every chunk the manifest lists is verified (its bytes against their hash); one that is damaged,
missing, or not listed is to be computed again (:func:`prepare`).  A manifest that cannot be read
is rebuilt from the study and the chunks that pass a reading check (their metadata, columns, rows
and case range); a folder of another study is refused.  Files are written whole, by rename, or not
at all (:func:`write_bytes_atomic`); the folder is locked while it is prepared
(:func:`~smoothride.studies.lock.locked`).
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import re
from collections.abc import Iterator
from pathlib import Path

from smoothride.errors import ConfigError
from smoothride.studies.cases import check, columns
from smoothride.studies.lock import HOST, alive, locked
from smoothride.studies.spec import Study

#: the manifest's layout; a manifest of another format is rebuilt
FORMAT = 2
MANIFEST = "manifest.json"
#: the chunk files, and nothing else, for a glob (pandas, DuckDB): six digits, no stray copy
CHUNK_GLOB = "chunk-[0-9][0-9][0-9][0-9][0-9][0-9].parquet"
#: the key of smoothride's entry in a chunk's Parquet schema metadata
METADATA_KEY = b"smoothride"


def chunk_path(out: Path, index: int) -> Path:
    """The file of chunk ``index`` in the results folder ``out``.

    Parameters
    ----------
    out : Path
        The results folder.
    index : int
        The chunk's number.

    Returns
    -------
    Path
        ``out/chunks/chunk-NNNNNN.parquet``.
    """
    return out / "chunks" / f"chunk-{index:06d}.parquet"


#: a temporary file of a chunk being written (:func:`write_bytes_atomic`), named with its host and pid
TEMPORARY = re.compile(r"\.chunk-[0-9]+\.parquet\.(?P<host>[A-Za-z0-9-]+)\.(?P<pid>[0-9]{1,10})\.tmp")


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def write_bytes_atomic(data: bytes, path: Path) -> None:
    """Write ``data`` to ``path`` via a temporary file, fsync and rename (and fsync the folder).

    Parameters
    ----------
    data : bytes
        What to write.
    path : Path
        Where: it holds either its old contents or ``data``, never a part.
    """
    tmp = path.with_name(f".{path.name}.{HOST}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError as exc:  # a full disk, a read-only folder: the chunk is not written, nothing lost
        tmp.unlink(missing_ok=True)
        raise ConfigError(f"{path}: cannot write ({exc.strerror or exc})") from None


def _remove_stale_temporaries(chunks: Path) -> None:
    """Delete the temporary files of writes that a killed run left half done on this host
    (their process, named in the file name, is gone).  Other hosts' files and files of
    another form are left alone; this process has written nothing yet, so its own are stale."""
    for tmp in chunks.glob(".chunk-*.tmp"):
        match = TEMPORARY.fullmatch(tmp.name)
        if match and match["host"] == HOST:
            pid = int(match["pid"])
            if pid == os.getpid() or not alive(pid):
                tmp.unlink(missing_ok=True)



def _new_manifest(study: Study) -> dict:
    fingerprint = study.fingerprint
    inputs = {key: {"path": study.raw[key.split(".")[0]][key.split(".")[1]], "resolved": path, "sha256": sha}
              for key, path, sha in study.inputs}
    return {"format": FORMAT, "study": study.raw, "hash": study.digest, "version": fingerprint["version"],
            "kernel": fingerprint["kernel"], "definition": fingerprint["definition"], "inputs": inputs,
            "n_cases": study.n_cases, "n_chunks": study.n_chunks, "chunk_size": study.chunk_size,
            "parameters": list(study.names), "metrics": list(study.metrics),
            "seed": study.raw.get("study", {}).get("seed", 0), "units": columns(study), "chunks": []}


class Unreadable(Exception):
    """The manifest is missing, not JSON, or not a manifest of this format."""


_KINDS = {list: "a list", int: "an integer", dict: "a table"}


def read_manifest(out: Path) -> dict:
    """The manifest of the results folder ``out``.

    Parameters
    ----------
    out : Path
        The results folder.

    Returns
    -------
    dict
        The manifest as written.

    Raises
    ------
    Unreadable
        Where it is missing or not a manifest.
    ConfigError
        Where another smoothride's format wrote it.
    """
    path = out / MANIFEST
    try:
        doc = json.loads(path.read_bytes())
    except FileNotFoundError:
        raise Unreadable("missing") from None
    except (OSError, ValueError) as exc:  # UnicodeDecodeError and JSONDecodeError are ValueErrors
        raise Unreadable(f"not a JSON manifest: {exc}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("hash"), str):
        raise Unreadable("not a manifest (no study hash)")
    if doc.get("format", 1) != FORMAT:
        raise ConfigError(f"{out} holds results written by another smoothride (manifest format "
                          f"{doc.get('format', 1)!r}, this one writes {FORMAT}); use another out folder",
                          parameter="out")
    needed = (("chunks", list), ("n_cases", int), ("n_chunks", int), ("chunk_size", int), ("units", dict))
    for key, kind in needed:
        if not isinstance(doc.get(key), kind):
            raise Unreadable(f"its {key!r} is missing or not {_KINDS[kind]}")
    return doc


def write_manifest(out: Path, manifest: dict, entries: dict[int, dict]) -> None:
    """Write ``manifest`` into ``out``, listing ``entries`` (atomically).

    Parameters
    ----------
    out : Path
        The results folder.
    manifest : dict
        The manifest; its ``chunks`` are replaced by ``entries`` in index order.
    entries : dict
        Chunk index -> its entry (:func:`entry`).
    """
    manifest["chunks"] = [entries[i] for i in sorted(entries)]
    write_bytes_atomic(json.dumps(manifest, indent=1).encode(), out / MANIFEST)


def entry(study_or_manifest, index: int, data: bytes) -> dict:
    """The manifest's entry for chunk ``index`` written as ``data``.

    Parameters
    ----------
    study_or_manifest : Study or dict
        The study, or its manifest.
    index : int
        The chunk's index.
    data : bytes
        The chunk file's bytes.

    Returns
    -------
    dict
        ``index``, ``file``, ``cases``, ``rows``, ``sha256`` and ``bytes``.
    """
    lo, hi = case_range(study_or_manifest, index)
    return {"index": index, "file": f"chunks/{chunk_path(Path(), index).name}", "cases": [lo, hi],
            "rows": hi - lo, "sha256": _sha256(data), "bytes": len(data)}


def case_range(study_or_manifest, index: int) -> tuple[int, int]:
    """The cases ``[lo, hi)`` of chunk ``index``.

    Parameters
    ----------
    study_or_manifest : Study or dict
        The study, or its manifest.
    index : int
        The chunk's index.

    Returns
    -------
    lo, hi : int
        Its first case and one past its last.
    """
    if isinstance(study_or_manifest, Study):
        size, n = study_or_manifest.chunk_size, study_or_manifest.n_cases
    else:
        size, n = study_or_manifest["chunk_size"], study_or_manifest["n_cases"]
    return index * size, min((index + 1) * size, n)


def _listed(manifest: dict) -> dict[int, dict]:
    """The manifest's chunk entries that are well formed and fit its study's case ranges."""
    entries = {}
    for e in manifest["chunks"]:
        try:
            index, cases, rows, sha = e["index"], e["cases"], e["rows"], e["sha256"]
            lo, hi = case_range(manifest, index)
            fits = 0 <= index < manifest["n_chunks"] and cases == [lo, hi] and rows == hi - lo
        except (TypeError, KeyError, ValueError):
            continue
        if fits and isinstance(sha, str):
            entries[index] = e
    return entries


def verified(out: Path, manifest: dict) -> Iterator[tuple[int, dict, bytes | None]]:
    """``(index, entry, bytes)`` of each chunk the manifest lists, ``bytes`` None where the file is
    missing or not the bytes recorded (damaged).

    Parameters
    ----------
    out : Path
        The results folder.
    manifest : dict
        Its manifest.

    Yields
    ------
    index : int
        The chunk's index.
    entry : dict
        Its manifest entry.
    data : bytes or None
        Its file's bytes, None where missing or damaged.
    """
    for index, e in sorted(_listed(manifest).items()):
        try:
            data = chunk_path(out, index).read_bytes()
        except OSError:
            yield index, e, None
            continue
        intact = len(data) == e.get("bytes", len(data)) and _sha256(data) == e["sha256"]
        yield index, e, data if intact else None


def _chunk_metadata(data: bytes):
    """``(smoothride's metadata, the Parquet file)`` of a chunk's bytes; raises on damage."""
    import pyarrow.parquet as pq

    parquet = pq.ParquetFile(io.BytesIO(data))
    meta = (parquet.schema_arrow.metadata or {}).get(METADATA_KEY)
    return (None if meta is None else json.loads(meta)), parquet


def _recovered(out: Path, study: Study) -> dict[int, dict]:
    """Entries of the chunk files in ``out`` that pass a reading check for ``study``: the study's
    hash, chunk number and case range in the metadata; the columns, the rows, the case numbers
    and the parameter values of the study.  A chunk of another study is refused."""
    import numpy as np

    entries = {}
    names = list(columns(study))
    for index in range(study.n_chunks):
        path = chunk_path(out, index)
        try:
            data = path.read_bytes()
        except OSError:
            continue
        cases, rows = study.chunk(index)
        try:
            meta, parquet = _chunk_metadata(data)
            if meta is None:
                raise ConfigError(f"{out} holds Parquet files that this smoothride did not write "
                                  f"({path.name}); use another out folder", parameter="out")
            if meta.get("study") != study.digest:
                raise ConfigError(f"{out} holds the results of another study ({path.name}: hash "
                                  f"{str(meta.get('study'))[:12]}); use another out folder", parameter="out")
            frame = parquet.read().to_pandas()
            ok = (meta.get("chunk") == index and meta.get("cases") == [int(cases[0]), int(cases[-1]) + 1]
                  and list(frame.columns) == names and len(frame) == len(cases)
                  and np.array_equal(frame["case"].to_numpy(), cases)
                  and np.array_equal(frame[list(study.names)].to_numpy(dtype=float), rows))
        except ConfigError:
            raise
        except Exception:  # noqa: BLE001 - a damaged file, whatever pyarrow makes of it: recomputed
            ok = False
        if ok:
            entries[index] = entry(study, index, data)
    return entries


def _refuse_other_study(out: Path, old: dict, study: Study) -> None:
    """Refuse ``out`` if its manifest ``old`` is of another study than ``study``, saying what changed."""
    if old["hash"] == study.digest:
        return
    new = _new_manifest(study)
    if old.get("definition") != new["definition"]:
        why = "the study's definition differs"
    elif old.get("inputs", {}).keys() != new["inputs"].keys():
        why = "the study names other files"
    elif changed := [f"{key} ({new['inputs'][key]['path']})" for key in new["inputs"]
                     if old["inputs"][key].get("sha256") != new["inputs"][key]["sha256"]]:
        why = f"{', '.join(changed)} changed since these results were computed"
    elif old.get("version") != new["version"]:
        why = f"they were computed by smoothride {old.get('version')}, this is {new['version']}"
    else:
        why = "they were computed with other kernel sources"
    raise ConfigError(f"{out} holds the results of another study (hash {old['hash'][:12]}): {why}; "
                      f"use another out folder", parameter="out")


def prepare(study: Study, out: Path) -> list[int]:
    """Create or check the results folder and verify its chunks; return the chunks to compute.

    Parameters
    ----------
    study : Study
        The study.
    out : Path
        The results folder.

    Returns
    -------
    list of int
        The chunks that are missing, damaged or not listed in the manifest, in order.

    Raises
    ------
    ConfigError
        If ``out`` holds the results of another study (or of this study with changed files, or
        from another package or kernel version), or another sweep holds it.
    """
    return prepared(study, Path(out))[2]


def prepared(study: Study, out: Path) -> tuple[dict, dict[int, dict], list[int]]:
    """``(manifest, its verified entries, chunks to compute)``; the manifest is written if it changed.

    The base car and the road are built first: a study that cannot run is refused before any folder is made.

    Parameters
    ----------
    study : Study
        The study.
    out : Path
        Its results folder.

    Returns
    -------
    manifest : dict
        The folder's manifest.
    entries : dict
        Chunk index -> entry, of the chunks verified intact.
    missing : list of int
        The chunks still to compute.
    """
    check(study)
    with locked(out):
        try:
            (out / "chunks").mkdir(exist_ok=True)
        except OSError as exc:
            raise ConfigError(f"{out / 'chunks'}: cannot make the folder ({exc.strerror})") from None
        _remove_stale_temporaries(out / "chunks")
        try:
            old = read_manifest(out)
        except Unreadable:
            old = None
        if old is not None:
            _refuse_other_study(out, old, study)
            entries = {i: e for i, e, data in verified(out, old) if data is not None}
        else:  # missing or unreadable: rebuilt from the chunks that pass the reading check
            entries = _recovered(out, study)
        manifest = _new_manifest(study)
        manifest["chunks"] = [entries[i] for i in sorted(entries)]
        if manifest != old:
            write_manifest(out, manifest, entries)
    return manifest, entries, [i for i in range(study.n_chunks) if i not in entries]

