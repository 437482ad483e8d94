"""All-or-nothing output folders: files are written to a hidden sibling folder and moved into place only
when every one of them is written, so a failure (or Ctrl-C) never leaves a half-written folder.

A folder remembers, in a hidden manifest (``MANIFEST``), which command wrote which of its files. A command
removes only the files that the manifest says its own earlier run wrote there and that this run does not
write again (an online map's discoveries.png beside a later known-map run would be stale); a file the
manifest does not list is never removed (so a folder written before manifests existed keeps its old
outputs).
A folder that holds another command's outputs (a sweep's results.csv, a run's trajectory.csv) is refused
before anything runs, so that the two never mix, as is a path that cannot be made (a file or a dangling
symbolic link on the way, a folder without write permission).

A staging folder or file is named ``.NAME.navesc-HOST-PID-XXXXXXXX`` (HOST a hash of the machine's name, PID
the process's): one that a process of this machine left behind when it was killed (SIGKILL cannot be caught;
SIGTERM and Ctrl-C clean up) is removed by the next run into the same place, once that process is gone. A
folder created on the way to an output is removed again if the writing fails."""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import shutil
import socket
import stat
import tempfile
from pathlib import Path

from ..errors import ScenarioError

__all__ = ["MANIFEST", "OUTPUTS", "check_output_folder", "check_output_path", "clear_stale_staging",
           "made_parents", "os_errors", "output_folder", "staging_prefix"]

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
NAME_BYTES = 100  # our choice: the bytes of an output's name kept in its staging name (a name has at most 255)
_HOST = hashlib.sha256(socket.gethostname().encode()).hexdigest()[:8]  # our choice: 8 hex digits name the machine


def _cut(name: str) -> str:
    return name.encode()[:NAME_BYTES].decode("utf-8", "ignore")


def staging_prefix(name: str) -> str:
    """The start of the name of a staging folder or file for the output ``name``, by this process:
    ``.NAME.navesc-HOST-PID-`` (mkdtemp and mkstemp add eight random characters, and a suffix)."""
    return f".{_cut(name)}.navesc-{_HOST}-{os.getpid()}-"


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # another user's process: running
        return True
    return True


def clear_stale_staging(folder, name: str) -> None:
    """Remove what a navesc process of this machine that is no longer running left in ``folder`` while it
    staged the output ``name``: its staging folder (of files only) or its staging file."""
    prefix = f".{_cut(name)}.navesc-{_HOST}-"
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    for entry in entries:
        # the PID, then tempfile's 8 random characters, then a suffix (a staging file's .gif, .html, ...)
        rest = re.fullmatch(r"([0-9]+)-[a-z0-9_]{8}(\.[^./]*)?", entry.name[len(prefix):]) \
            if entry.name.startswith(prefix) else None
        if rest is None or _running(int(rest.group(1))):
            continue
        with contextlib.suppress(OSError):
            if entry.is_dir(follow_symlinks=False):
                if not any(item.is_dir(follow_symlinks=False) for item in os.scandir(entry.path)):
                    shutil.rmtree(entry.path)
            elif entry.is_file(follow_symlinks=False):
                os.unlink(entry.path)


def _refuse(problem: str, flag: str, path) -> None:
    raise ScenarioError(problem, flag, str(path))


@contextlib.contextmanager
def os_errors(action: str, flag: str, path):
    """``with os_errors("cannot write", "--out", path):`` an OSError in the block (a name too long, a folder
    on the way without permission, a full disk) becomes the one-line ScenarioError ``PATH: FLAG: ACTION:
    what the system said``."""
    try:
        yield
    except OSError as err:
        raise ScenarioError(f"{action}: {err.strerror or err}", flag, str(path)) from None


def check_output_path(path, flag: str) -> None:
    """Raise a one-line ScenarioError (naming ``flag`` and the path) if ``path`` could not be written, before
    anything runs: a file or a dangling symbolic link on the way to it, the nearest existing folder on the way
    (or the path itself, an existing folder) without write permission, a name the system refuses. Creates
    nothing."""
    path = Path(path)
    with os_errors("cannot use", flag, path):  # a name too long, a folder on the way without permission to look in
        if path.is_symlink() and not path.exists():
            _refuse("is a symbolic link to a missing target", flag, path)
        if path.is_dir() and not os.access(path, os.W_OK | os.X_OK):
            _refuse("no permission to write in this folder", flag, path)
        for folder in path.parents:
            try:
                mode = os.stat(folder).st_mode
            except (FileNotFoundError, NotADirectoryError):
                if folder.is_symlink():
                    _refuse(f"{folder} on the way is a symbolic link to a missing target", flag, path)
                continue
            if not stat.S_ISDIR(mode):
                _refuse(f"{folder} on the way is a file, not a folder", flag, path)
            if not os.access(folder, os.W_OK | os.X_OK):
                _refuse(f"no permission to write in {folder}", flag, path)
            return


@contextlib.contextmanager
def made_parents(folder):
    """``with made_parents(folder):`` creates ``folder`` and the folders on the way to it that are missing;
    if the block fails, those it created are removed again (while empty)."""
    folder = Path(folder)
    missing = [p for p in (folder, *folder.parents) if not p.exists() and not p.is_symlink()]
    folder.mkdir(parents=True, exist_ok=True)
    try:
        yield
    except BaseException:
        for p in missing:  # the deepest first
            with contextlib.suppress(OSError):
                p.rmdir()
        raise


def _manifest(out: Path) -> tuple[str | None, set]:
    """(the command that last wrote ``out``, the files it wrote), or (None, set()) without a manifest."""
    try:
        lines = (out / MANIFEST).read_text().splitlines()
    except (OSError, UnicodeDecodeError):
        return None, set()
    return (lines[0], set(lines[1:])) if lines and lines[0] in OUTPUTS else (None, set())


def check_output_folder(out, kind: str, flag: str = "--out") -> None:
    """Raise a one-line ScenarioError (naming ``flag``) if ``out`` cannot take ``kind``'s outputs: it is a
    file, it holds another command's outputs, or it could not be written (``check_output_path``)."""
    out = Path(out)
    with os_errors("cannot use", flag, out):  # a name too long, a folder on the way without permission
        exists, is_dir = out.exists(), out.is_dir()
    if exists and not is_dir:
        raise ScenarioError("exists and is not a folder", flag, str(out))
    check_output_path(out, flag)
    if not is_dir:
        return
    owner, _ = _manifest(out)
    others = [k for k in OUTPUTS if k != kind and (owner == k or (owner is None and (out / _SIGNATURE[k]).exists()))]
    if others:
        raise ScenarioError(f"holds the outputs of `navesc {others[0]}` ({_SIGNATURE[others[0]]}); choose another "
                            "folder", flag, str(out))


def _commit(tmp: Path, out: Path, kind: str, flag: str) -> None:
    """Move the files of ``tmp`` into the existing folder ``out``: checked first, so that a file that cannot
    be replaced (a folder of that name) stops the commit before anything is moved."""
    written = {item.name for item in tmp.iterdir()} - {MANIFEST}
    for name in sorted(written | {MANIFEST}):
        if (out / name).is_dir():
            raise ScenarioError(f"cannot write {name}: a folder of that name is in the way", flag, str(out))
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
def output_folder(out, kind: str, flag: str = "--out"):
    """``with output_folder(out, "run") as tmp:`` write into ``tmp``; on success its files replace those of
    ``out`` (created if missing) and the manifest records them; on an exception nothing under ``out``
    changes (and the folders made on the way to it are removed again). ``kind`` is the command ("run",
    "sweep" or "bench"); ``flag`` names the path in errors."""
    if kind not in OUTPUTS:
        raise ValueError(f"kind must be one of {sorted(OUTPUTS)}, got {kind!r}")
    out = Path(out)
    check_output_folder(out, kind, flag)
    with made_parents(out.parent):
        clear_stale_staging(out.parent, out.name)
        tmp = Path(tempfile.mkdtemp(prefix=staging_prefix(out.name), dir=out.parent))
        try:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o777 & ~umask)  # a folder's usual permissions (mkdtemp makes it private, 0700)
            yield tmp
            names = sorted(item.name for item in tmp.iterdir())
            (tmp / MANIFEST).write_text("\n".join([kind, *names]) + "\n")
            if out.exists():
                _commit(tmp, out, kind, flag)
            else:
                os.replace(tmp, out)
        finally:
            if tmp.exists():
                shutil.rmtree(tmp, ignore_errors=True)
