"""Output directories checked before any work, and files written atomically.

:func:`prepare_out_dir` is called by every command that writes, before it computes
anything: the directory must be (or become) a directory, be writable and have room.
:func:`write_atomic` writes beside the target and renames, so a reader, a resumed sweep
or an interrupted run sees either the old file or the complete new one.
"""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from crankfilm.errors import InputError

__all__ = ["MIN_FREE_BYTES", "check_names", "prepare_out_dir", "write_atomic"]

#: Free space an output directory needs before a run starts [bytes].
MIN_FREE_BYTES = 50_000_000


def _existing_ancestor(p: Path) -> Path:
    for q in (p, *p.parents):
        if os.path.lexists(q):
            return q
    return Path(".")


def check_names(p: Path, field: str) -> None:
    """Refuse a path the file system cannot hold (a name or the whole path too long).

    Raises
    ------
    InputError
        Naming ``field``.
    """
    text = str(p)
    if not text.strip() or "\x00" in text:
        raise InputError(field, text or "''", "not a directory name")
    anc = _existing_ancestor(p.absolute())
    try:
        name_max = os.pathconf(anc if anc.is_dir() else anc.parent, "PC_NAME_MAX")
        path_max = os.pathconf(anc if anc.is_dir() else anc.parent, "PC_PATH_MAX")
    except (OSError, ValueError):
        name_max, path_max = 255, 4096
    if any(len(os.fsencode(part)) > name_max for part in p.parts):
        raise InputError(field, text, f"a name in the path is longer than {name_max} bytes")
    if len(os.fsencode(str(p.absolute()))) >= path_max:
        raise InputError(field, text, f"the path is longer than {path_max} bytes")


def prepare_out_dir(path: str | os.PathLike, field: str = "--out",
                    need_bytes: float = MIN_FREE_BYTES) -> Path:
    """Check ``path`` as an output directory and create it; before any work.

    Parameters
    ----------
    path
        The directory the command will write into (created with its parents).
    field
        The option named in errors.
    need_bytes
        Free space required on its file system [bytes].

    Returns
    -------
    Path
        The directory, now existing.

    Raises
    ------
    InputError
        If it is a file or a device, lies under a file, cannot be created or written, or
        its file system has too little space.
    """
    p = Path(path).expanduser()
    check_names(p, field)
    text = str(path)
    if os.path.lexists(p) and not p.is_dir():
        raise InputError(field, text, "exists and is not a directory (a file or a device)")
    anc = _existing_ancestor(p)
    if not anc.is_dir():
        raise InputError(field, text, f"lies under {anc}, which is a file, not a directory")
    if not os.access(anc, os.W_OK | os.X_OK):
        raise InputError(field, text, f"cannot write in {anc} (permission denied)")
    free = shutil.disk_usage(anc).free
    if free < need_bytes:
        raise InputError(field, text, f"only {free / 1e6:.3g} MB free on its file system; "
                         f"needs at least {need_bytes / 1e6:.3g} MB")
    try:
        p.mkdir(parents=True, exist_ok=True)
        # access() may say yes where the file system says no (read-only mounts, ACLs).
        with tempfile.TemporaryFile(dir=p):
            pass
    except OSError as exc:
        why = ("a name in the path is too long" if exc.errno == errno.ENAMETOOLONG
               else f"cannot be written: {exc.strerror or type(exc).__name__}")
        raise InputError(field, text, why) from None
    return p


def write_atomic(path: str | os.PathLike, write: Callable[[Path], object]) -> None:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it to ``path``.

    The temporary name keeps the suffix (``.loads.png.<pid>.tmp.png``), so writers that
    choose a format from it (matplotlib) work unchanged.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp{path.suffix}")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
