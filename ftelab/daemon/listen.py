"""The daemon's Unix socket: taking it over from a stale daemon, and who is on the other end."""

from __future__ import annotations

import asyncio
import logging
import os
import socket
import struct
from pathlib import Path

from ftelab.paths import ensure_private_dir

log = logging.getLogger("ftelab.daemon")


class StartupError(Exception):
    """The daemon cannot start (socket owned by another daemon, bad directory, ...)."""


def prepare_socket(path: Path) -> None:
    """Refuse if a live daemon owns the socket; remove a stale one."""
    ensure_private_dir(path.parent)
    if path.exists() or path.is_symlink():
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
