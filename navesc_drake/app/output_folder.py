"""All-or-nothing output folders: files are written to a hidden sibling folder and moved into place only
when every one of them is written, so a failure (or Ctrl-C) never leaves a half-written folder.

A folder remembers, in a hidden manifest (``MANIFEST``), which command wrote which of its files. A command
removes only the files that the manifest says its own earlier run wrote there and that this run does not
write again (an online map's discoveries.png beside a later known-map run would be stale); a file the
manifest does not list is never removed (so a folder written before manifests existed keeps its old
outputs).
A folder that holds another command's outputs (a sweep's results.csv, a run's trajectory.csv) is refused
before anything runs, so that the two never mix."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

from ..errors import ScenarioError

__all__ = ["MANIFEST", "OUTPUTS", "check_output_folder", "output_folder"]

# the files each command may write into its output folder
OUTPUTS = {
    "run": frozenset({"trajectory.csv", "summary.json", "trajectory.png", "discoveries.png", "wheel_speeds.png",
                      "tracking.png", "replay.html"}),
    "sweep": frozenset({"results.csv", "summary.json", "success_rate.png", "clearance_histogram.png"}),
    "bench": frozenset({"bench.json", "work_precision.png"}),
}
# a file that only that command writes: how a folder written before the manifest existed is recognised
_SIGNATURE = {"run": "trajectory.csv", "sweep": "results.csv", "bench": "bench.json"}
MANIFEST = ".navesc-outputs"  # first line the command, then one file name a line


def _manifest(out: Path) -> tuple[str | None, set]:
    """(the command that last wrote ``out``, the files it wrote), or (None, set()) without a manifest."""
    try:
        lines = (out / MANIFEST).read_text().splitlines()
    except (OSError, UnicodeDecodeError):
        return None, set()
    return (lines[0], set(lines[1:])) if lines and lines[0] in OUTPUTS else (None, set())


def check_output_folder(out, kind: str) -> None:
    """Raise a one-line ScenarioError (field ``--out``) if ``out`` cannot take ``kind``'s outputs: it is a
    file, or it holds another command's outputs."""
    out = Path(out)
    try:
        exists, is_dir = out.exists(), out.is_dir()
    except OSError as err:  # a name too long, a folder on the way without permission
        raise ScenarioError(f"cannot use: {err.strerror or err}", "--out", str(out)) from None
    if exists and not is_dir:
        raise ScenarioError("exists and is not a folder", "--out", str(out))
    if not is_dir:
        return
    owner, _ = _manifest(out)
    others = [k for k in OUTPUTS if k != kind and (owner == k or (owner is None and (out / _SIGNATURE[k]).exists()))]
    if others:
        raise ScenarioError(f"holds the outputs of `navesc {others[0]}` ({_SIGNATURE[others[0]]}); choose another "
                            "folder", "--out", str(out))


def _commit(tmp: Path, out: Path, kind: str) -> None:
    """Move the files of ``tmp`` into the existing folder ``out``: checked first, so that a file that cannot
    be replaced (a folder of that name) stops the commit before anything is moved."""
    written = {item.name for item in tmp.iterdir()} - {MANIFEST}
    for name in sorted(written | {MANIFEST}):
        if (out / name).is_dir():
            raise ScenarioError(f"cannot write {name}: a folder of that name is in the way", "--out", str(out))
    owner, before = _manifest(out)
    for item in tmp.iterdir():
        os.replace(item, out / item.name)
    tmp.rmdir()
    if owner == kind:  # files this command wrote here before and did not write now: not left stale
        for name in (before & OUTPUTS[kind]) - written:
            stale = out / name
            if stale.is_file():
                stale.unlink()


@contextlib.contextmanager
def output_folder(out, kind: str):
    """``with output_folder(out, "run") as tmp:`` write into ``tmp``; on success its files replace those of
    ``out`` (created if missing) and the manifest records them; on an exception nothing under ``out``
    changes. ``kind`` is the command ("run", "sweep" or "bench")."""
    if kind not in OUTPUTS:
        raise ValueError(f"kind must be one of {sorted(OUTPUTS)}, got {kind!r}")
    out = Path(out)
    check_output_folder(out, kind)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # a folder's usual permissions (mkdtemp makes it private, 0700)
    try:
        yield tmp
        names = sorted(item.name for item in tmp.iterdir())
        (tmp / MANIFEST).write_text("\n".join([kind, *names]) + "\n")
        if out.exists():
            _commit(tmp, out, kind)
        else:
            os.replace(tmp, out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
