"""The daemon's files on disk: the runtime directory, the socket path, the TCP token file and
recording names (no process, no socket)."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from ftelab import wire
from ftelab.daemon.listen import StartupError, prepare_socket, write_token
from ftelab.daemon.recorder import recording_name
from ftelab.daemon.schema import CommandError
from ftelab.paths import PathError, ensure_private_dir
from ftelab.recording import write_sidecar


def _mode(path: Path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_runtime_dir_is_created_private(tmp_path: Path) -> None:
    """Oracle: paths.py: a runtime directory the daemon makes is mode 0700."""
    d = ensure_private_dir(tmp_path / "a" / "run")
    assert _mode(d) == 0o700


def test_an_existing_runtime_dir_is_checked_never_changed(tmp_path: Path) -> None:
    """Oracle: an existing directory is never chmodded: a 0755 one (also through a symlink) is used
    as it is; a group- or other-writable one is refused, naming its mode, and stays as it was."""
    d = tmp_path / "shared"
    d.mkdir()
    os.chmod(d, 0o755)
    ensure_private_dir(d)
    assert _mode(d) == 0o755
    link = tmp_path / "link"
    link.symlink_to(d)
    ensure_private_dir(link)
    assert _mode(d) == 0o755
    for unsafe in (0o775, 0o757, 0o777):
        os.chmod(d, unsafe)
        with pytest.raises(PathError, match=f"mode {unsafe:04o}.*writ"):
            ensure_private_dir(d)
        assert _mode(d) == unsafe
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(PathError, match="not a directory"):
        ensure_private_dir(f)


@pytest.mark.parametrize("kind", ["regular file", "directory", "symlink"])
def test_only_a_socket_is_replaced(tmp_path: Path, kind: str) -> None:
    """Oracle: only a socket that no daemon answers may be replaced: a regular file, a directory or
    a symlink at the socket path is refused, saying what it is, and nothing is deleted."""
    path = tmp_path / "d.sock"
    target = tmp_path / "target"
    target.write_text("precious\n")
    if kind == "regular file":
        path.write_text("precious\n")
    elif kind == "directory":
        path.mkdir()
    else:
        path.symlink_to(target)
    with pytest.raises(StartupError, match=f"is a {kind}, not a socket"):
        prepare_socket(path)
    assert os.path.lexists(path) and target.read_text() == "precious\n"
    if kind == "regular file":
        assert path.read_text() == "precious\n"


def test_token_file_is_private_from_its_creation(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Oracle: the token file is created 0600 (never briefly readable: even with umask 0), an old
    token is replaced, and a symlink at its path is refused without touching its target."""
    path = tmp_path / "tcp-token"
    old = os.umask(0)
    try:
        write_token(path, "first")
    finally:
        os.umask(old)
    assert _mode(path) == 0o600 and path.read_text() == "first\n"
    write_token(path, "second")
    assert _mode(path) == 0o600 and path.read_text() == "second\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tcp-token"]
    path.unlink()
    target = tmp_path / "elsewhere"
    target.write_text("mine\n")
    os.chmod(target, 0o644)
    path.symlink_to(target)
    with pytest.raises(StartupError, match="symlink"):
        write_token(path, "third")
    assert target.read_text() == "mine\n" and _mode(target) == 0o644 and path.is_symlink()


@pytest.mark.parametrize(
    ("name", "why"),
    [
        ("../../escaped.csv", "directory"),
        ("/tmp/abs.csv", "directory"),
        ("~/home.csv", "directory"),
        ("sub/x.csv", "directory"),
        ("a\\b.csv", "directory"),
        ("..", "'..'"),
        ("x..csv", "'..'"),
        (".hidden.csv", "starts with"),
        ("~x.csv", "starts with"),
        ("", "empty"),
        ("tab\there.csv", "control"),
    ],
)
def test_recording_names_are_checked(name: str, why: str) -> None:
    """Oracle: a recording name is a plain file name in the recordings directory: separators,
    '..', a leading dot or '~' are refused as bad_args naming the name and the reason."""
    with pytest.raises(CommandError) as err:
        recording_name(name)
    assert err.value.code == wire.BAD_ARGS and repr(name) in err.value.message and why in err.value.message


def test_recording_names_end_csv() -> None:
    """Oracle: the name ends .csv (added if missing), so the sidecar (.json) is never the CSV."""
    assert recording_name("flight.csv") == "flight.csv"
    assert recording_name("flight") == "flight.csv"
    assert recording_name("same.json") == "same.json.csv"
    assert Path(recording_name("same.json")).with_suffix(".json").name != recording_name("same.json")


def test_the_sidecar_never_writes_through_a_symlink(tmp_path: Path) -> None:
    """Oracle: the sidecar's temporary file is created, never followed: a symlink (or a file left
    by a crash) there is replaced, its target untouched."""
    target = tmp_path / "elsewhere"
    target.write_text("mine\n")
    (tmp_path / "r.json.tmp").symlink_to(target)
    path = write_sidecar(tmp_path / "r.csv", {"status": "recording"})
    assert path == tmp_path / "r.json" and '"status": "recording"' in path.read_text()
    assert target.read_text() == "mine\n" and not (tmp_path / "r.json.tmp").exists()
