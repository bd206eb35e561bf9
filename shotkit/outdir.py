"""Output folders that never destroy what shotkit did not write.

A run writes into a hidden temporary folder next to its target and renames it into
place at the end (:func:`output_folder`), so a failed or interrupted run leaves nothing
behind and a previous output stays as it was. A folder is replaced only when it is a
previous shotkit output: it holds the marker file :data:`MARKER`, which lists every file
shotkit wrote there, and nothing else has been added since. Anything else is refused
(:class:`~shotkit.errors.OutputError`, exit 2) unless ``force`` is given; even then the
filesystem root, the home folder, the current folder and every folder holding one of
them, and a folder holding a file the shot reads (shot, scene, meshes, a glTF file and
its buffers and images) are never replaced.

Temporary folders are named ``.NAME.tmp-PID-TOKEN`` (and a replaced output, for the
instant of the swap, ``.NAME.old-PID-TOKEN``); each holds a marker naming its process.
A run removes such folders left next to its target by processes that no longer exist
(a run killed with SIGKILL), and only those.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import re
import secrets
import shutil
import signal
import socket
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from shotkit import __version__
from shotkit.errors import OutputError
from shotkit.safeio import check_name_lengths
from shotkit.signals import check_interrupt

__all__ = [
    "MARKER",
    "abandon",
    "add_to_marker",
    "check_target",
    "clean_stale",
    "is_shotkit_output",
    "output_folder",
    "write_marker",
]

#: The file that marks a folder as a shotkit output (JSON: version, shot, files).
MARKER = ".shotkit-output"
_FORMAT = "shotkit-output/1"
_WORK_RE = re.compile(r"^\.(?P<name>.+)\.(?P<kind>tmp|old)-(?P<pid>\d+)-(?P<token>[0-9a-f]{8})$")


def _read_marker(folder: Path) -> dict[str, Any] | None:
    """The marker of ``folder`` as a mapping, or None if absent or not shotkit's."""
    path = folder / MARKER
    try:
        if not path.is_file() or path.is_symlink() or path.stat().st_size > 64 * 1024 * 1024:
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("format") != _FORMAT:
        return None
    return data


def _listing(folder: Path) -> tuple[set[str], set[str]]:
    """Relative paths (POSIX) of the files and of the folders under ``folder``."""
    files: set[str] = set()
    dirs: set[str] = set()
    for root, dirnames, filenames in os.walk(folder):
        rel = Path(root).relative_to(folder)
        for d in dirnames:
            dirs.add((rel / d).as_posix())
        for f in filenames:
            files.add((rel / f).as_posix())
    return files, dirs


def is_shotkit_output(folder: Path) -> tuple[bool, str]:
    """Whether ``folder`` is a previous shotkit output that may be replaced.

    Returns
    -------
    ok : bool
    why : str
        When not ok, what was found instead (for the message).
    """
    marker = _read_marker(folder)
    if marker is None:
        return False, f"was not written by shotkit (no {MARKER} marker)"
    written = set(marker.get("files", []))
    written.add(MARKER)
    files, dirs = _listing(folder)
    parents = {p.as_posix() for f in written for p in Path(f).parents if p != Path(".")}
    extra = sorted((files - written) | (dirs - parents))
    if extra:
        shown = ", ".join(extra[:3]) + (f" and {len(extra) - 3} more" if len(extra) > 3 else "")
        return False, f"holds files shotkit did not write ({shown})"
    return True, ""


def _homes() -> list[Path]:
    """The user's home folders: ``$HOME`` and the account's own (they differ where a CI
    job or a sandbox sets ``HOME``), resolved; none that cannot be found."""
    found: list[Path] = []
    with contextlib.suppress(RuntimeError, KeyError, OSError):
        found.append(Path.home().resolve())
    with contextlib.suppress(ImportError, KeyError, OSError, AttributeError):
        import pwd  # optional: POSIX only (no pwd on Windows)

        found.append(Path(pwd.getpwuid(os.getuid()).pw_dir).resolve())
    return [h for h in dict.fromkeys(found) if h != Path(h.anchor)]  # a home of "/": none


def _protected(final: Path, inputs: Iterable[Path]) -> str | None:
    """Why ``final`` may never be replaced, even with ``force`` (None: it may)."""
    resolved = final.resolve()  # the root itself is refused earlier, by check_target
    for home in _homes():
        if resolved == home:
            return "it is your home folder"
        if resolved in home.parents:
            return f"it holds your home folder ({home})"
    cwd = Path.cwd().resolve()
    if resolved == cwd or resolved in cwd.parents:
        return "it is the current folder or one of its parents"
    for p in inputs:
        # the file itself and, for a symbolic link, the link: neither is ever replaced
        for q in dict.fromkeys((p.resolve(), p.parent.resolve() / p.name)):
            if resolved == q or resolved in q.parents:
                return f"it holds an input of this shot ({p})"
    return None


def check_target(final: Path, *, force: bool = False, inputs: Iterable[Path] = ()) -> None:
    """Refuse an output folder that must not be written, before any work is done.

    Parameters
    ----------
    final
        The output folder.
    force
        Replace an existing folder that is not a shotkit output.
    inputs
        Every file the shot reads (shot, scene, meshes, glTF and its buffers and
        images; ``shotkit.api.shot_inputs``): a folder holding one is never replaced.

    Raises
    ------
    OutputError
        The target is a file, a protected folder, a folder shotkit did not write
        (without ``force``), or cannot be written.
    """
    check_name_lengths(final, "--out")  # ENAMETOOLONG, before anything is looked at
    name = final.name
    if name in ("", ".", "..") or final.resolve() == Path(final.resolve().anchor):
        raise OutputError(
            f"--out {final}: not a usable output folder (give a folder to create, such"
            " as out/myshot)"
        )
    why = _protected(final, inputs)
    if why is not None and (final.exists() or final.is_symlink()):
        raise OutputError(f"--out {final}: refusing to replace it: {why}")
    if final.is_symlink():
        raise OutputError(f"--out {final}: is a symbolic link; give the folder it points to")
    if final.exists():
        if not final.is_dir():
            raise OutputError(f"--out {final}: is an existing file, not a folder; remove it first")
        ok, reason = is_shotkit_output(final)
        if not ok and not force and any(final.iterdir()):
            raise OutputError(
                f"--out {final}: the folder exists and {reason}; choose another folder, or"
                " give --force to replace it"
            )
        err = _probe(final)
        if err is not None:
            raise OutputError(f"--out {final}: the existing folder cannot be replaced: {err}")
    probe = final.parent  # the nearest folder that exists: where the path will be made
    while not probe.exists():
        if probe.is_symlink() or probe == probe.parent:
            break
        probe = probe.parent
    if probe.exists() and not probe.is_dir():
        raise OutputError(f"--out {final}: {probe} is a file, not a folder")
    if probe.exists():
        err = _probe(probe)
        if err is not None:
            raise OutputError(f"--out {final}: cannot write in {probe}: {err}")


def _probe(folder: Path) -> str | None:
    """Why new entries cannot be made in ``folder`` (None: they can), by trying it: the
    only test that also holds for root, immutable folders and read-only mounts."""
    probe = folder / f".shotkit-probe-{os.getpid()}-{secrets.token_hex(4)}"
    try:
        probe.mkdir()
    except OSError as exc:
        return _reason(exc)
    probe.rmdir()
    return None


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # EPERM: it exists, as another user's
        return True
    return True


def clean_stale(parent: Path) -> list[Path]:
    """Remove the work folders of dead shotkit runs in ``parent``; returns what it removed.

    A folder is removed only if its name has the work-folder form, it holds a shotkit
    marker naming the same process id and this host, and that process no longer exists.
    """
    removed: list[Path] = []
    try:
        entries = list(parent.iterdir())
    except OSError:
        return removed
    host = socket.gethostname()
    for entry in entries:
        m = _WORK_RE.match(entry.name)
        if not m or entry.is_symlink() or not entry.is_dir():
            continue
        marker = _read_marker(entry)
        if marker is None:
            continue
        pid = int(m["pid"])
        if marker.get("pid") != pid or marker.get("host") != host or _alive(pid):
            continue
        shutil.rmtree(entry, ignore_errors=True)
        if not entry.exists():
            removed.append(entry)
    return removed


def write_marker(folder: Path, shot: str, files: Iterable[str] | None = None) -> None:
    """Write the marker of a finished output: it lists every file now in ``folder``.

    Parameters
    ----------
    folder : Path
    shot : str
        The shot's name.
    files : iterable of str, optional
        The files the run says it wrote (POSIX paths relative to ``folder``). Given, they
        must be exactly the files in ``folder``: a writer that left an unlisted file, or
        listed one it did not write, is a bug (RuntimeError), not a marker that lies.
    """
    found, _ = _listing(folder)
    found.discard(MARKER)
    if files is not None:
        said = set(files)
        if said != found:
            unlisted, missing = sorted(found - said), sorted(said - found)
            raise RuntimeError(
                f"{folder}: the files written are not the files listed"
                f" (not listed: {unlisted}; listed but absent: {missing})"
            )
    _write_marker(folder, shot, found)


def _write_marker(folder: Path, shot: str | None, files: Iterable[str]) -> None:
    """The marker: format, version, the process that wrote it, the shot and its files
    (a work folder's has no shot yet)."""
    data = {
        "format": _FORMAT,
        "shotkit_version": __version__,
        "shot": shot,
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "files": sorted(files),
    }
    (folder / MARKER).write_text(json.dumps(data, indent=1, sort_keys=True) + "\n", "utf-8")


def add_to_marker(folder: Path, name: str) -> bool:
    """List the file ``name`` (just written into ``folder`` by another command: a
    report, an export) in the marker of ``folder``, if it is a shotkit output, so the
    folder stays one shotkit may replace. Returns whether ``folder`` is an output.

    Raises
    ------
    OutputError
        The marker cannot be rewritten.
    """
    data = _read_marker(folder)
    if data is None or not data.get("shot"):  # not an output (or a run's work folder)
        return False
    files = set(data.get("files", []))
    if name in files:
        return True
    data["files"] = sorted(files | {name})
    path = folder / MARKER
    tmp = path.with_name(f"{MARKER}.tmp-{os.getpid()}-{secrets.token_hex(4)}")
    try:
        tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        raise OutputError(f"{folder}: cannot update its {MARKER}: {_reason(exc)}") from None
    finally:
        tmp.unlink(missing_ok=True)
    return True


def abandon(
    folder: contextlib.AbstractContextManager[Path], error: BaseException
) -> OutputError | None:
    """Leave an :func:`output_folder` entered by hand (a task's, on an engine) with
    ``error``: its temporary folder is removed and nothing is raised. Returns the
    ``OutputError`` the folder made of ``error`` (an OSError of a full disk, worded for
    the folder, as a run in one process says it), else None."""
    try:
        folder.__exit__(type(error), error, error.__traceback__)
    except OutputError as exc:
        return exc
    except BaseException:  # the folder is removed all the same
        pass
    return None


class TaskFolders:
    """The output folders of tasks run side by side on an engine (``api.run_shots``,
    ``check_shots``): ``opened[i]`` is task ``i``'s entered :func:`output_folder` and its
    temporary folder; :meth:`abort` (``run_tasks``'s) abandons it, and
    :meth:`run` ends a worker's OSError as what that folder made of it (a full disk, in
    the words a run in one process says it)."""

    def __init__(self, cancelled: BaseException) -> None:
        self.opened: dict[int, tuple[contextlib.AbstractContextManager[Path], Path]] = {}
        self._cancelled = cancelled  # what a task that never ran is left with
        self._worded: dict[int, OutputError] = {}  # id(error) -> its folder's words

    def abort(self, i: int, error: BaseException | None) -> None:
        entry = self.opened.pop(i, None)
        if entry is not None:
            said = abandon(entry[0], error if error is not None else self._cancelled)
            if said is not None and error is not None:
                self._worded[id(error)] = said

    def run(self, tasks: Callable[[], object]) -> None:
        """``tasks()`` (``run_tasks`` with :meth:`abort`); a worker's OSError that its
        folder worded (a full disk) ends as those words, as with ``--jobs 1``."""
        try:
            tasks()
        except OSError as exc:
            said = self._worded.get(id(exc))
            if said is not None:
                raise said from None
            raise


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """SIGINT and SIGTERM wait until the block is left (where the platform allows)."""
    mask = getattr(signal, "pthread_sigmask", None)
    if mask is None:
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    previous = mask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        mask(signal.SIG_SETMASK, previous)


def _work_dir(final: Path, kind: str) -> Path:
    return final.parent / f".{final.name}.{kind}-{os.getpid()}-{secrets.token_hex(4)}"


def _reason(exc: OSError) -> str:
    return {
        errno.EACCES: "permission denied",
        errno.EPERM: "operation not permitted (an immutable or protected folder?)",
        errno.EROFS: "read-only file system",
        errno.ENOSPC: "no space left on the device",
        errno.ENOTDIR: "a part of the path is a file, not a folder",
        errno.EDQUOT: "disk quota exceeded",
    }.get(exc.errno or 0, (exc.strerror or str(exc)).lower())


def _oserror(final: Path, exc: OSError) -> OutputError:
    return OutputError(f"--out {final}: cannot write the output folder: {_reason(exc)}")


@contextlib.contextmanager
def output_folder(
    final: Path, shot: str, *, force: bool = False, inputs: Iterable[Path] = ()
) -> Iterator[Path]:
    """Yield a new temporary folder next to ``final``; on success it replaces ``final``.

    The target is checked first (:func:`check_target`), then the work folders of dead
    runs next to it are removed (:func:`clean_stale`) and the temporary folder is made
    (with the umask's mode). On any exception -- KeyboardInterrupt and termination
    included -- the temporary folder is removed and ``final`` is left as it was. The
    caller writes the marker (:func:`write_marker`) into the folder before leaving.

    Raises
    ------
    OutputError
        Refused target, or a folder that cannot be made or renamed into place.
    """
    inputs = list(inputs)
    check_target(final, force=force, inputs=inputs)
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _oserror(final, exc) from None
    clean_stale(final.parent)
    tmp = _work_dir(final, "tmp")
    try:
        tmp.mkdir()
        _write_marker(tmp, None, ())  # names this process, for clean_stale
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise _oserror(final, exc) from None
    try:
        yield tmp
        check_interrupt()
        marker = _read_marker(tmp)
        if marker is None or not marker.get("shot"):
            raise RuntimeError("output folder finished without its marker (write_marker)")
        # the target may have changed while the shot ran: check it again
        check_target(final, force=force, inputs=inputs)
        old = None
        with _signals_held():  # the two renames happen both or neither
            if final.exists():
                old = _work_dir(final, "old")
                os.replace(final, old)
            try:
                os.replace(tmp, final)
            except OSError:
                if old is not None:
                    os.replace(old, final)
                raise
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise _oserror(final, exc) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
