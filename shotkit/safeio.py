"""Reading files a user (or someone else) may have put in shotkit's way, safely.

A path may name a FIFO (opening it for reading blocks until a writer comes, forever),
a device (``/dev/zero`` never ends) or a folder, and a small PNG may decode into
gigabytes (a decompression bomb: 48 KB of PNG hold a 20000 x 20000 image).
:func:`open_regular` opens a file without blocking and refuses anything but a regular
file; :func:`read_image` also checks an image's size in its header before decoding it.
:func:`not_regular` says what an existing non-regular path is, for writers that must
not open one as their target.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import struct
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import IO, TYPE_CHECKING

from shotkit.errors import OutputError, SpecError
from shotkit.limits import MAX_FRAME_SIDE

if TYPE_CHECKING:
    from PIL import Image

__all__ = [
    "ENVIRONMENT_ERRNOS",
    "NotRegular",
    "check_name_lengths",
    "environment_error",
    "errno_in_text",
    "fd2_to",
    "kind_of",
    "not_regular",
    "open_regular",
    "read_image",
    "refuse_non_regular",
]

_PNG = b"\x89PNG\r\n\x1a\n"

#: OSErrors that are the machine's limits, never shotkit's bugs, in words. A worker
#: hands them back as they are (``shotkit.parallel``), so that ``--jobs N`` reports a
#: full disk in the same line as ``--jobs 1``.
ENVIRONMENT_ERRNOS = {
    errno.ENOSPC: "no space left on the device",
    errno.EDQUOT: "disk quota exceeded",
    errno.ENAMETOOLONG: "file name too long",
    errno.EROFS: "read-only file system",
}


#: How tools that print C's error text (USD, ffmpeg) say the errnos worth telling apart.
_ERRNO_WORDS = (
    ("No space left on device", errno.ENOSPC),
    ("Disk quota exceeded", errno.EDQUOT),
    ("File name too long", errno.ENAMETOOLONG),
    ("Read-only file system", errno.EROFS),
    ("Permission denied", errno.EACCES),
    ("Is a directory", errno.EISDIR),
)


def errno_in_text(text: str) -> int | None:
    """The errno whose ``strerror`` words a tool's error text holds (None: none)."""
    for words, code in _ERRNO_WORDS:
        if words in text:
            return code
    return None


@contextlib.contextmanager
def fd2_to(target: IO[bytes]) -> Iterator[None]:
    """Within the block, file descriptor 2 (stderr, as C code and child processes see
    it) is ``target``: what a library prints there, or a process started here inherits,
    goes to ``target`` instead of the terminal."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        os.dup2(target.fileno(), 2)
        try:
            yield
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
    finally:
        os.close(saved)


def environment_error(exc: BaseException) -> str | None:
    """The one-line report of an OSError of :data:`ENVIRONMENT_ERRNOS` (None: another)."""
    if not isinstance(exc, OSError) or exc.errno not in ENVIRONMENT_ERRNOS:
        return None
    where = exc.filename if isinstance(exc.filename, str) else ""
    if len(where) > 120:
        where = where[:60] + "..." + where[-57:]
    return f"{where or 'shotkit'}: cannot write: {ENVIRONMENT_ERRNOS[exc.errno]}"


class NotRegular(SpecError):
    """A path to read is not a regular file (a FIFO, a device, a socket, a folder)."""


def kind_of(mode: int) -> str:
    """What a file of ``mode`` is, in words (for messages)."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def not_regular(path: Path) -> str | None:
    """What ``path`` is when it exists and is not a regular file (following links);
    None when it is a regular file or does not exist."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return None
    return None if stat.S_ISREG(mode) else kind_of(mode)


def refuse_non_regular(path: Path, label: str = "") -> None:
    """Raise ``OutputError`` when the output file ``path`` exists and is not a regular
    file (a FIFO would block the writer, a device swallow the output); ``label`` is the
    option that named it (``--gltf``), put before the path in the message."""
    what = not_regular(path)
    if what is not None:
        raise OutputError(
            f"{label + ' ' if label else ''}{path}: is {what}, not a file; not replaced"
        )


def _name_max(path: Path) -> int:
    """The longest name (bytes) the file system of ``path``'s nearest existing folder
    takes (255 where it cannot say)."""
    probe = Path(os.path.abspath(path))
    while not os.path.isdir(probe) and probe != probe.parent:
        probe = probe.parent
    try:
        return int(os.pathconf(probe, "PC_NAME_MAX"))
    except (OSError, ValueError):
        return 255


def check_name_lengths(path: Path, label: str = "") -> None:
    """Raise ``OutputError`` when a name in ``path`` is longer than its file system takes
    (ENAMETOOLONG: 255 bytes on most), before anything is made; ``label`` as above."""
    limit = _name_max(path)
    for part in Path(path).parts:
        size = len(os.fsencode(part))
        if size > limit:
            shown = part[:24] + "..." if len(part) > 27 else part
            raise OutputError(
                f"{label + ' ' if label else ''}{path}: the name {shown!r} is {size} bytes,"
                f" over the file system's limit of {limit}"
            )


def open_regular(path: Path) -> IO[bytes]:
    """``path`` opened for reading in binary, if it is a regular file.

    The file is opened non-blocking (a FIFO's open returns at once) and checked on the
    open descriptor, so nothing can be swapped in between.

    Raises
    ------
    NotRegular
        It is a FIFO, a device, a socket or a folder (exit 2).
    OSError
        It cannot be opened (missing, permission denied, ...).
    """
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise NotRegular(f"{path}: is {kind_of(mode)}, not a regular file; not read")
        os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def _too_large(path: Path, w: int, h: int, max_side: int) -> SpecError:
    return SpecError(
        f"{path}: an image of {w}x{h} pixels, over the limit of {max_side} pixels a side"
        " (a decompression bomb?); not read"
    )


def read_image(path: Path, max_side: int = MAX_FRAME_SIDE) -> Image.Image:
    """The image at ``path``, decoded as RGB, when each side is at most ``max_side``.

    A PNG's size is read from its header before anything is decoded; for other formats
    from Pillow's header parse (which decodes nothing). Pillow's own bomb check
    (``DecompressionBombWarning`` / ``DecompressionBombError``) is caught as well.

    Raises
    ------
    NotRegular
        Not a regular file (exit 2).
    SpecError
        An image over the size limit (exit 2).
    OSError, ValueError, PIL.UnidentifiedImageError
        Not a readable image.
    """
    from PIL import Image  # start-up: --help loads safeio, not PIL

    with open_regular(path) as fh:
        head = fh.read(24)
        if head[:8] == _PNG and head[12:16] == b"IHDR":
            w, h = struct.unpack(">II", head[16:24])
            if w > max_side or h > max_side:
                raise _too_large(path, w, h, max_side)
        fh.seek(0)
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            try:
                with Image.open(fh) as img:
                    w, h = img.size
                    if w > max_side or h > max_side:
                        raise _too_large(path, w, h, max_side)
                    return img.convert("RGB")
            except (Image.DecompressionBombError, Image.DecompressionBombWarning) as exc:
                raise SpecError(f"{path}: {exc}; not read") from None
