"""Writing results without clobbering anything: the one place that touches output paths.

The rules (README, "Bad input, failures and what is written"):

* A file option (``--plot``) names a regular file or a new path in an existing, writable
  directory; devices, FIFOs, sockets and directories are refused, and so is ``''``. A symbolic
  link is followed: the file it points to is replaced, the link stays. All of this is checked
  *before* any work, by creating and removing a probe file in the directory.
* A file is written to a temporary sibling (``.resgame-tmp-*``) and renamed over the target only
  when complete; on any failure (disk full, interruption, SIGTERM) the temporary file is removed
  and the target is left as it was.
* A results directory (``reproduce --out DIR``) is built in a sibling ``.resgame-partial-DIR-PID``
  and moved into place at the end. An existing DIR must be empty, or a results directory written
  by resgame earlier (it holds :data:`MARKER`) and ``--force`` given: then the whole set is
  replaced, so no stale file of an older run stays beside the new ones. A partial directory left
  by a killed run (its PID no longer alive on this host; from another host, untouched for a
  day) is removed by the next run.
"""

from __future__ import annotations

import contextlib
import errno
import functools
import json
import os
import secrets
import shutil
import stat
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from .errors import OutputError, os_reason

#: The file that marks a directory as written by ``resgame reproduce``.
MARKER = ".resgame-results.json"
_TMP_PREFIX = ".resgame-tmp-"
_PARTIAL = ".resgame-partial-"
_OLD = ".resgame-old-"


def temporary_name(directory: str | os.PathLike[str], prefix: str, suffix: str = "") -> str:
    """A fresh, unused name for a temporary in ``directory``, to create with :func:`create_new`.

    The name comes first and the file second, so a caller that assigns the name before creating
    the file can always find the file in its cleanup, whatever interrupts it. With ``mkstemp`` a
    SIGTERM handler's exception could land after the file existed but before its name was
    returned, and the file was left behind: 1 of 150 random SIGTERMs into cache saves did this
    (measured 2026-12-24)."""
    return str(Path(directory) / f"{prefix}{secrets.token_hex(8)}{suffix}")


def create_new(name: str) -> int:
    """Create ``name`` for writing, only if it does not exist (O_EXCL, mode 0o600); its fd."""
    return os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)


def _probe_directory(directory: Path, option: str) -> None:
    """Create and remove a file in ``directory``: the only reliable writability test (root
    ignores permission bits; a read-only file system does not)."""
    name = temporary_name(directory, f"{_TMP_PREFIX}probe-")
    try:
        os.close(create_new(name))
    except OSError as exc:
        raise OutputError(f"{option}: cannot write in directory {str(directory)!r}: {os_reason(exc)}") from None
    finally:
        with contextlib.suppress(OSError):
            os.unlink(name)


def check_output_file(path: str | os.PathLike[str], option: str) -> Path:
    """The file a ``option`` path will be written to (symlinks resolved), checked before work."""
    text = os.fspath(path)
    if not text:
        raise OutputError(f"{option} must name a file, got ''")
    p = Path(text)
    try:
        real = Path(os.path.realpath(p))
        st = os.stat(real) if real.exists() else None
    except OSError as exc:
        raise OutputError(f"{option}: cannot use {text!r}: {os_reason(exc)}") from None
    if p.is_symlink() and st is None:
        raise OutputError(f"{option}: {text!r} is a symbolic link to a missing file")
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            raise OutputError(f"{option}: {text!r} is a directory, not a file")
        if not stat.S_ISREG(st.st_mode):
            raise OutputError(
                f"{option}: {text!r} is not a regular file (a device, FIFO or socket); refusing to replace it"
            )
    parent = real.parent
    if not parent.exists():
        raise OutputError(f"{option}: directory {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise OutputError(f"{option}: {str(parent)!r} is not a directory")
    _probe_directory(parent, option)
    return real


def write_atomic(path: Path, write: Callable[[Path], None], option: str = "output") -> Path:
    """Run ``write(temporary path)`` and rename the result over ``path`` (see module docstring)."""
    target = check_output_file(path, option)
    tmp = temporary_name(target.parent, _TMP_PREFIX, target.suffix)
    try:
        os.close(create_new(tmp))
        write(Path(tmp))
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, _mode_for(target))
        os.replace(tmp, target)
    except OSError as exc:
        raise OutputError(f"{option}: could not write {str(path)!r}: {os_reason(exc)}") from None
    finally:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
    return target


def _mode_for(target: Path) -> int:
    """The mode a written file gets: the replaced file's, else 0o666 less the umask (what
    ``open()`` would give; ``mkstemp``'s 0o600 is for the temporary only)."""
    try:
        return stat.S_IMODE(os.stat(target).st_mode)
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def write_text_atomic(path: Path, text: str, option: str = "output") -> Path:
    return write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"), option)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


#: A temporary written by a process on another machine is removed only once it has not changed
#: for this long. Its PID means nothing here: a cache directory shared by the nodes of a cluster
#: would otherwise lose another node's file while that node is still writing it.
FOREIGN_STALE_SECONDS = 24 * 3600.0


@functools.cache
def _host_tag() -> str:
    import hashlib
    import socket

    return hashlib.sha256(socket.gethostname().encode("utf-8", "surrogateescape")).hexdigest()[:8]


def owner_tag() -> str:
    """This process as the names of its temporaries carry it: ``PID@HOST``, where HOST is 8 hex
    digits of a hash of the host name (no ``-``, which separates the parts of those names)."""
    return f"{os.getpid()}@{_host_tag()}"


def left_behind(tag: str, path: Path) -> bool:
    """Whether the temporary ``path``, named with the owner ``tag`` of :func:`owner_tag`, was left
    by a process that is gone, and may be removed: on this host, when its PID is not alive; from
    another host, when it has not changed for :data:`FOREIGN_STALE_SECONDS`. A bare PID (the names
    before host tags) counts as this host's."""
    pid, _, host = tag.partition("@")
    if not pid.isdigit():
        return False
    if host and host != _host_tag():
        try:
            return time.time() - path.lstat().st_mtime > FOREIGN_STALE_SECONDS
        except OSError:
            return False
    return int(pid) != os.getpid() and not _alive(int(pid))


def remove_stale_partials(directory: Path, name: str) -> None:
    """Remove partial and old result directories that killed runs left next to ``name``."""
    for prefix in (_PARTIAL, _OLD):
        for p in directory.glob(f"{prefix}{name}-*"):
            if left_behind(p.name.rsplit("-", 1)[-1], p):
                shutil.rmtree(p, ignore_errors=True)


def check_results_dir(out: str | os.PathLike[str], force: bool, option: str = "--out") -> Path:
    """The directory ``reproduce`` may write to, checked before any work (module docstring)."""
    text = os.fspath(out)
    if not text:
        raise OutputError(f"{option} must name a directory, got ''")
    p = Path(os.path.realpath(text))
    if p.exists():
        if not p.is_dir():
            raise OutputError(f"{option}: {text!r} exists and is not a directory")
        entries = [e for e in p.iterdir()]
        if entries:
            if not (p / MARKER).is_file():
                raise OutputError(
                    f"{option}: {text!r} is not empty and was not written by resgame reproduce; choose a new or empty directory"
                )
            if not force:
                raise OutputError(f"{option}: {text!r} holds earlier results; use --force to replace the whole set")
    parent = p.parent
    if not parent.is_dir():
        raise OutputError(f"{option}: directory {str(parent)!r} does not exist")
    _probe_directory(parent, option)
    return p


@contextlib.contextmanager
def staged_results_dir(out: Path, force: bool, meta: dict[str, Any], option: str = "--out") -> Iterator[Path]:
    """Yield a fresh partial directory; on success it becomes ``out`` (module docstring)."""
    target = check_results_dir(out, force, option)
    remove_stale_partials(target.parent, target.name)
    stage = target.parent / f"{_PARTIAL}{target.name}-{owner_tag()}"
    shutil.rmtree(stage, ignore_errors=True)
    try:
        stage.mkdir()
    except OSError as exc:
        raise OutputError(f"{option}: cannot create {str(stage)!r}: {os_reason(exc)}") from None
    try:
        yield stage
        (stage / MARKER).write_text(json.dumps({**meta, "written": time.strftime("%Y-%m-%dT%H:%M:%S")}))
        old = None
        if target.exists():
            old = target.parent / f"{_OLD}{target.name}-{owner_tag()}"
            os.replace(target, old)  # the empty or earlier-results directory (checked above)
        try:
            os.replace(stage, target)
        except OSError:
            if old is not None:
                os.replace(old, target)
            raise
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except OSError as exc:
        code = errno.errorcode.get(exc.errno or 0, "")
        raise OutputError(
            f"{option}: could not write the results into {str(out)!r}: {os_reason(exc)}{f' ({code})' if code else ''}"
        ) from None
    finally:
        shutil.rmtree(stage, ignore_errors=True)
