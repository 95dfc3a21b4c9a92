"""Writing output files safely: atomic writes and the clean-up of their temporary files.

Every file papilio writes (``results.nc``, checkpoints, VTK frames, figures, animations,
summaries) goes through :func:`atomic_output`: the data are written to a hidden temporary file
in the destination's folder and renamed over the destination (:func:`os.replace`, atomic on
POSIX and Windows), so a reader or a crash never sees half a file. The file gets an ordinary
file's permissions (``0o666`` less the umask, as ``open()`` would give), not the ``0o600`` of
:func:`tempfile.mkstemp`.

A process killed while writing leaves its temporary file behind; the temporaries are named
``.NAME.XXXXXXXX.papilio-tmp.EXT`` so that :func:`remove_stale_temporaries` can find and
remove exactly those (``papilio run`` does before it writes into a folder).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from papilio.errors import ConfigError

#: Marker in the name of every temporary file written by :func:`atomic_output`.
TEMP_MARKER = ".papilio-tmp"


def _file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextmanager
def atomic_output(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path to write, renamed over ``path`` when the block ends without error.

    The temporary file sits in ``path``'s folder (created if missing) and ends with the same
    suffix (writers that choose the format by the suffix, e.g. an MP4 writer, still work). On
    an exception (including ``KeyboardInterrupt``) it is removed and ``path`` is untouched.

    Parameters
    ----------
    path
        The destination file.

    Yields
    ------
    Path
        The temporary file (exists, empty) to write to.
    """
    dest = Path(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=dest.parent, prefix=f".{dest.stem}.",
                                suffix=f"{TEMP_MARKER}{dest.suffix}")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, _file_mode())
        os.replace(tmp, dest)
    finally:
        tmp.unlink(missing_ok=True)


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_output`); returns ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        Destination.
    data : bytes
        Content.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    with atomic_output(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_output`).

    Parameters
    ----------
    path : str or os.PathLike
        Destination.
    text : str
        Content.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    return atomic_write_bytes(path, text.encode("utf-8"))


def remove_stale_temporaries(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary files a killed writer left in ``folder`` and its sub-folders.

    Only files named by :func:`atomic_output` (hidden, with :data:`TEMP_MARKER`) are removed.

    Parameters
    ----------
    folder : str or os.PathLike
        Folder searched (recursively).

    Returns
    -------
    list of Path
        The files removed.
    """
    root = Path(folder)
    if not root.is_dir():
        return []
    removed = []
    for p in sorted(root.rglob(f".*{TEMP_MARKER}*")):
        if p.is_file():
            p.unlink(missing_ok=True)
            removed.append(p)
    return removed


def refuse_file_as_folder(path: str | os.PathLike[str], option: str = "--out") -> Path:
    """Refuse an output folder that is an existing file (checked before anything is computed).

    Parameters
    ----------
    path
        The folder as the user gave it.
    option
        The command-line option it came from, for the message.

    Returns
    -------
    Path
        ``path`` (it does not exist, or is a folder).

    Raises
    ------
    papilio.errors.ConfigError
        ``path`` exists and is not a folder.
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"{option} = {str(path)!r}: exists and is not a folder")
    return folder


def output_folder(text: str, option: str = "--out") -> Path:
    """Check a user's output folder and create it; one-line errors naming the option.

    Refused: an empty name (it would write into the current folder), a name with a NUL
    character, a path that is a file or lies under a file, and a folder that cannot be created
    or written to (e.g. under ``/proc`` or without permission).

    Parameters
    ----------
    text
        The folder as the user gave it.
    option
        The command-line option (or key) it came from, for the message.

    Returns
    -------
    Path
        The folder (it exists and is writable).

    Raises
    ------
    papilio.errors.ConfigError
        What is wrong, on one line.
    """
    if not isinstance(text, str) or not text.strip():
        raise ConfigError(f"{option} = {text!r}: give a folder name (an empty name would write "
                          "into the current folder)")
    if "\x00" in text:
        raise ConfigError(f"{option} = {text!r}: a folder name cannot contain a NUL character")
    path = refuse_file_as_folder(text, option)
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise ConfigError(f"{option} = {text!r}: {str(parent)!r} is a file, not a folder")
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as err:
        why = err.strerror or type(err).__name__
        raise ConfigError(f"{option} = {text!r}: cannot create or write to this folder ({why})"
                          ) from None
    return path
