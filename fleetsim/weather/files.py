"""The files of a weather dataset folder: their SHA-256 record, reading metadata.yaml and the Parquet tables."""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from fleetsim.exceptions import WeatherDataError

#: metadata.yaml's record of the dataset's own files: {file name: sha256}, written by save() and checked by load().
FILES_KEY = "dataset_files"


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes (hex), read in 1-MB blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def input_file_record(path: Path, role: str) -> dict[str, str]:
    """A reader's record of one input file for ``provenance``: its role, name and SHA-256 (no path, no time)."""
    return {"role": role, "name": path.name, "sha256": file_sha256(path)}


def read_metadata(path: Path) -> dict[str, Any]:
    """metadata.yaml as a mapping (empty if the file is empty); not YAML or not a mapping is an error."""
    try:
        meta = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "(file)"
        raise WeatherDataError(path, where, None, f"not valid YAML ({getattr(exc, 'problem', exc)})") from None
    if meta is None:
        return {}
    if not isinstance(meta, dict):
        raise WeatherDataError(path, "(top level)", type(meta).__name__, "metadata.yaml must hold a mapping of keys")
    return meta


def check_files(directory: Path, meta: dict[str, Any]) -> None:
    """The dataset's files against the hashes save() recorded (a dataset written before they were recorded, or by
    hand, has none: not checked)."""
    recorded = meta.get(FILES_KEY)
    if not isinstance(recorded, dict):
        return
    for fname, digest in recorded.items():
        path = directory / str(fname)
        actual = file_sha256(path) if path.is_file() else digest
        if actual != digest:
            raise WeatherDataError(
                path, "file", f"sha256 {actual[:12]}…",
                f"changed since the dataset was written (metadata.yaml records {str(digest)[:12]}…): a truncated or "
                f"edited file; re-import or regenerate the dataset (an edit on purpose: delete the file's line under "
                f"'{FILES_KEY}' in metadata.yaml)",
            )


def read_table(path: Path, columns: Sequence[str]) -> pd.DataFrame:
    """A Parquet table that must have ``columns``."""
    try:
        frame = pd.read_parquet(path)
    except Exception as exc:  # pyarrow raises several types for a truncated or foreign file
        raise WeatherDataError(path, "file", None, f"not a readable Parquet table ({type(exc).__name__}: {exc})") from None
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise WeatherDataError(path, "columns", list(frame.columns), f"the columns {missing} are missing")
    return frame
