"""The output folder of a batch, checked before anything is written (every experiment kind: docs/batch.md), and
the folder of a kind that writes its results whole at the end, put in place at once (:func:`write_atomically`)."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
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


def write_atomically(out: Path, write: Callable[[Path], None], *, keep_others: bool = False) -> None:
    """Call ``write(tmp_dir)``, then put ``tmp_dir`` in place of ``out`` (an older fleetsim folder is replaced).

    ``keep_others`` (``--force`` into a folder that is not a results folder): the written files are moved into
    ``out`` one by one instead, so its other files are left alone.
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it private; the result folder is an ordinary one
    try:
        write(tmp)
        if out.is_dir() and keep_others and not is_results_folder(out):
            for item in sorted(tmp.iterdir()):
                os.replace(item, out / item.name)
            tmp.rmdir()
        elif out.exists():
            old = out.parent / f".{out.name}.old-{os.getpid()}"
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
