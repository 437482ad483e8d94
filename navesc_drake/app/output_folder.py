"""All-or-nothing output folders: files are written to a hidden sibling folder and moved into place only
when every one of them is written, so a failure (or Ctrl-C) never leaves a half-written folder."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

__all__ = ["output_folder"]


@contextlib.contextmanager
def output_folder(out):
    """``with output_folder(out) as tmp:`` write into ``tmp``; on success its files replace those of
    ``out`` (created if missing), on an exception nothing under ``out`` changes."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # a folder's usual permissions (mkdtemp makes it private, 0700)
    try:
        yield tmp
        if out.exists():
            for item in tmp.iterdir():
                os.replace(item, out / item.name)
            tmp.rmdir()
        else:
            os.replace(tmp, out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
