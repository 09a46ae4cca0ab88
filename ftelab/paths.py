"""Where the daemon's socket and runtime files live.

Default socket: ``$XDG_RUNTIME_DIR/ftelab/daemon.sock`` (fallback ``/tmp/ftelab-<uid>/``), in a
directory of mode 0700 owned by the user (created so; an existing directory is checked, never
changed: ours, and not group or other writable); ``--socket`` or ``FTELAB_SOCKET`` overrides it.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path


class PathError(Exception):
    """The runtime directory is unusable (wrong owner or permissions)."""


def runtime_dir() -> Path:
    base = os.environ.get("XDG_RUNTIME_DIR")
    path = Path(base) / "ftelab" if base else Path("/tmp") / f"ftelab-{os.getuid()}"
    return path


def ensure_private_dir(path: Path) -> Path:
    """Create ``path`` with mode 0700 if it does not exist; an existing one is checked, never
    changed: it must be a directory of ours that nobody else may write to."""
    try:
        path.mkdir(mode=0o700, parents=True)
    except FileExistsError:
        pass
    try:
        st = path.stat()
    except OSError as exc:
        raise PathError(f"{path}: cannot use it: {exc.strerror or exc}") from None
    if not stat.S_ISDIR(st.st_mode):
        raise PathError(f"{path} is not a directory; refusing to use it")
    if st.st_uid != os.getuid():
        raise PathError(f"{path} belongs to uid {st.st_uid}, not to you (uid {os.getuid()}); refusing to use it")
    mode = stat.S_IMODE(st.st_mode)
    if mode & 0o022:
        raise PathError(f"{path} has mode {mode:04o}: others may write to it (group or other writable); refusing to use it")
    return path


def default_socket() -> Path:
    env = os.environ.get("FTELAB_SOCKET")
    if env:
        return Path(env)
    return runtime_dir() / "daemon.sock"


def socket_path(arg: str | None) -> Path:
    """The socket path from a ``--socket`` argument, the environment, or the default."""
    return Path(arg) if arg else default_socket()


def config_dir() -> Path:
    """The user's ftelab settings (weather presets): ``$XDG_CONFIG_HOME/ftelab`` or ``~/.config/ftelab``."""
    base = os.environ.get("XDG_CONFIG_HOME")
    return (Path(base) if base else Path.home() / ".config") / "ftelab"


def user_weather_presets() -> Path:
    return config_dir() / "weather_presets.toml"
