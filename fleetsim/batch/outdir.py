"""The output folder of a batch, checked before anything is written (every experiment kind: docs/batch.md)."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from fleetsim.exceptions import ConfigError


def check_out_dir(out_dir: Path, *, force: bool = False, file: Any = "command line") -> None:
    """Refuse (:class:`ConfigError`, nothing written) an output folder that is a file, an existing folder that is not
    a fleetsim results folder (unless ``force``), or a place this process cannot write to."""
    field = "--out" if file == "command line" else "out"
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError(file, field, str(out_dir), "is a file, not a folder: choose a folder for the results")
    if out_dir.is_dir() and not force:
        others = sorted(p.name for p in out_dir.iterdir() if not p.name.startswith("."))
        if others and not is_results_folder(out_dir):
            shown = ", ".join(others[:4]) + (", …" if len(others) > 4 else "")
            raise ConfigError(file, field, str(out_dir),
                              f"the folder holds files that are not fleetsim results ({shown}): choose another folder, "
                              "or --force to write the results into it anyway (its other files are left alone)")
    probe = out_dir if out_dir.is_dir() else next((p for p in out_dir.parents if p.exists()), Path("."))
    if not probe.is_dir():
        raise ConfigError(file, field, str(out_dir), f"{probe} is a file, so the results folder cannot be made")
    try:
        with tempfile.NamedTemporaryFile(dir=probe, prefix=".fleetsim-write-test-"):
            pass
    except OSError as exc:
        raise ConfigError(file, field, str(out_dir), f"cannot write in {probe}: {exc.strerror or exc}") from None


def is_results_folder(out_dir: Path) -> bool:
    """A folder fleetsim wrote: a manifest, or the parts of a fleet store that has not finished yet."""
    return (out_dir / "manifest.json").is_file() or (out_dir / "parts" / "config.json").is_file()
