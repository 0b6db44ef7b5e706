"""An output directory a verb may write: checked first, locked, closed by a manifest.

A verb opens its ``--out`` with :class:`Destination` *after* validating its
input and *before* computing anything::

    with Destination(args.out, expected_bytes=..., command=...) as out:
        ...                                   # the work
        write_csv(out.path("eight_asmc.csv"), ...)
        out.finish(config=..., seed=...)      # manifest.json, written last

Opening creates the directory (with its parents), proves it writable by
creating and removing a probe file, checks that the file system has room for
``expected_bytes`` (with a margin) and takes an exclusive ``flock`` on the
directory itself, so a second writer on the same directory is refused at once;
the lock dies with its process, so a killed run never leaves the directory
locked, and no lock file appears among the outputs.  Every failure
is an :class:`util.errors.EnvironmentFailure` (exit 4) with one line.
:meth:`Destination.finish` removes the files of the verb's family an earlier
run's manifest listed that this run did not write, lists other files as
``stale`` and writes ``manifest.json`` (see :mod:`util.manifest`).
"""

from __future__ import annotations

import errno
import fcntl
import os
import shutil
import tempfile
from pathlib import Path

from .errors import EnvironmentFailure
from . import manifest

__all__ = ["Destination", "MARGIN", "check_room"]

#: Room asked for beyond the expected size (temporary copies while renaming).
MARGIN = 2.0
_MINIMUM_ROOM = 1 << 20


def _failure(directory: Path, reason: str) -> EnvironmentFailure:
    return EnvironmentFailure(f"--out {directory}: {reason}")


def _check_path(directory: Path) -> None:
    for parent in [directory, *directory.parents]:
        if parent.exists() and not parent.is_dir():
            what = "is a file" if parent == directory else f"lies under {parent}, which is a file"
            raise _failure(directory, f"{what}, not a directory")


def _create(directory: Path) -> list[Path]:
    """Create ``directory`` and its missing parents; the ones created, deepest last."""
    missing = [path for path in [directory, *directory.parents] if not path.exists()]
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        _remove(missing)
        raise _failure(directory, f"cannot create: {error.strerror or error}") from None
    return list(reversed(missing))


def _remove(created: list[Path]) -> None:
    """Undo :func:`_create` for directories still empty (a refused run leaves nothing)."""
    for path in sorted(created, key=lambda p: len(p.parts), reverse=True):
        try:
            path.rmdir()
        except OSError:
            pass


def _existing(directory: Path) -> Path:
    return next(path for path in [directory, *directory.parents] if path.exists())


def _size(count: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if count >= scale:
            return f"{count / scale:.1f} {unit}"
    return f"{count / 1e3:.1f} kB"


def _probe(directory: Path) -> None:
    try:
        handle, name = tempfile.mkstemp(dir=directory, prefix=".wmr-asmc-probe-")
        os.close(handle)
        os.unlink(name)
    except OSError as error:
        raise _failure(directory, f"not writable: {error.strerror or error}") from None


def check_room(directory: Path, expected_bytes: int) -> None:
    """EnvironmentFailure unless the file system of ``directory`` has room."""
    needed = max(_MINIMUM_ROOM, int(MARGIN * expected_bytes))
    free = shutil.disk_usage(_existing(Path(directory))).free
    if free < needed:
        raise _failure(Path(directory), f"needs about {_size(needed)} for this run, only "
                                        f"{_size(free)} free")


class Destination:
    """A checked, locked output directory (a context manager).

    Parameters
    ----------
    directory : the ``--out`` path
    expected_bytes : what the run will write, roughly [bytes]
    command : the command line, recorded in the manifest
    family : every name this verb writes here in any mode; earlier ones this
        run does not rewrite are removed (:func:`util.manifest.close_directory`)
    """

    def __init__(self, directory: str | Path, *, expected_bytes: int, command: list[str],
                 family: list[str] = ()):
        self.directory = Path(directory)
        self.family = list(family)
        self.expected_bytes = int(expected_bytes)
        self.command = list(command)
        self.written: list[str] = []
        self._lock = None

    def __enter__(self) -> "Destination":
        _check_path(self.directory)
        check_room(self.directory, self.expected_bytes)
        created = _create(self.directory)
        try:
            _probe(self.directory)
            self._acquire()
        except BaseException:
            _remove(created)
            raise
        return self

    def __exit__(self, *exc) -> None:
        if self._lock is not None:
            os.close(self._lock)
            self._lock = None

    def _acquire(self) -> None:
        # The lock is on the directory itself: no lock file among the outputs,
        # and the kernel drops it when the process ends, however it ends.
        handle = os.open(self.directory, os.O_RDONLY | os.O_DIRECTORY)
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            os.close(handle)
            if error.errno in (errno.EWOULDBLOCK, errno.EACCES):
                raise _failure(self.directory, "another wmr-asmc run is writing here; wait "
                                               "for it to finish or choose another --out") \
                    from None
            raise _failure(self.directory, f"cannot lock: {error.strerror}") from None
        self._lock = handle

    def path(self, name: str) -> Path:
        """``directory/name``, recorded as written by this run (a relative name)."""
        if name not in self.written:
            self.written.append(name)
        return self.directory / name

    def finish(self, **fields) -> Path:
        """Remove this directory's earlier outputs not rewritten, write manifest.json.

        ``fields`` (config, seed, status, ...) go into the manifest as given.
        """
        return manifest.close_directory(self.directory, self.written, self.family,
                                        self.command, fields)
