"""All-or-nothing output folders: files are written to a hidden sibling folder and moved into place only
when every one of them is written, so a failure (or Ctrl-C) never leaves a half-written folder."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

__all__ = ["OUTPUTS", "output_folder"]

# every file name the commands write into an output folder
OUTPUTS = frozenset({
    "trajectory.csv", "summary.json", "trajectory.png", "discoveries.png", "wheel_speeds.png", "tracking.png",
    "replay.html",
    "results.csv", "success_rate.png", "clearance_histogram.png",
})


@contextlib.contextmanager
def output_folder(out):
    """``with output_folder(out) as tmp:`` write into ``tmp``; on success its files replace those of
    ``out`` (created if missing), and the files of ``OUTPUTS`` that this run did not write are removed, so
    no output of an earlier run stays beside the new ones (other files are left alone); on an exception
    nothing under ``out`` changes."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # a folder's usual permissions (mkdtemp makes it private, 0700)
    try:
        yield tmp
        if out.exists():
            written = {item.name for item in tmp.iterdir()}
            for item in tmp.iterdir():
                os.replace(item, out / item.name)
            tmp.rmdir()
            for name in OUTPUTS - written:  # a file an earlier run wrote and this one did not: not left stale
                stale = out / name
                if stale.is_file():
                    stale.unlink()
        else:
            os.replace(tmp, out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
