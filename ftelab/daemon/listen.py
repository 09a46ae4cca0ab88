"""The daemon's Unix socket: taking it over from a stale daemon, and who is on the other end."""

from __future__ import annotations

import asyncio
import logging
import os
import socket
import stat
import struct
from pathlib import Path

from ftelab.paths import ensure_private_dir

log = logging.getLogger("ftelab.daemon")


class StartupError(Exception):
    """The daemon cannot start (socket owned by another daemon, bad directory, ...)."""


def prepare_socket(path: Path) -> None:
    """Refuse if a live daemon owns the socket; remove a stale one (a socket nobody answers).
    Anything else at the path (a file, a directory, a symlink) is refused and left alone."""
    ensure_private_dir(path.parent)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    if not stat.S_ISSOCK(st.st_mode):
        raise StartupError(f"{path} exists and is {_kind(st.st_mode)}, not a socket; refusing to replace it (remove it, or use --socket)")
    probe = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    probe.settimeout(1.0)
    try:
        probe.connect(str(path))
    except (ConnectionRefusedError, FileNotFoundError, socket.timeout, OSError):
        log.info("removing stale socket %s", path)
        path.unlink(missing_ok=True)
    else:
        raise StartupError(f"another ftelab daemon is running on {path} (stop it, or use --socket)")
    finally:
        probe.close()


def _kind(mode: int) -> str:
    if stat.S_ISLNK(mode):
        return "a symlink"
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISREG(mode):
        return "a regular file"
    return "a special file"


def write_token(path: Path, token: str) -> None:
    """Write the TCP token file, mode 0600 from its creation (a temporary file in the same
    directory, created exclusively, then renamed over the old token); a symlink or anything but a
    regular file at ``path`` is refused."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        pass
    else:
        if not stat.S_ISREG(st.st_mode):
            raise StartupError(f"{path} exists and is {_kind(st.st_mode)}, not a token file; refusing to replace it")
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o600)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(f"{token}\n")
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def peer_uid(writer: asyncio.StreamWriter) -> int:
    """The user id of the process at the other end of a Unix connection (-1 if unknown)."""
    sock = writer.get_extra_info("socket")
    try:
        creds = sock.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
        _pid, uid, _gid = struct.unpack("3i", creds)
    except (OSError, AttributeError):
        return -1
    return int(uid)


def is_ours(uid: int) -> bool:
    return uid == os.getuid()
