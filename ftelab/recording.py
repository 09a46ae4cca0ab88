"""CSV recordings with the canonical signal names, and their JSON sidecar.

The CSV's first row is the header (``t_s`` first, then every signal name, SI units in the names);
each following row is one recorded frame.  The sidecar (same path, ``.json``) says what produced it:
profile, scenario, loading, time step, versions, the unit of every column, and events.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import platform
from pathlib import Path
from typing import IO, Any, Sequence

import numpy as np

from ftelab import __version__

TEXT_ENCODING = "utf-8"
"""Every text file we write is UTF-8, whatever the locale (a note's "°" or "é" in an ASCII locale
must not fail the write)."""
TEXT_ERRORS = "backslashreplace"
"""A character UTF-8 cannot hold (a lone surrogate from an undecodable file name) is written as
its escape, never an error."""


class CsvRecorder:
    """Writes rows of signals to a CSV file, flushing after every block."""

    def __init__(self, path: Path, names: Sequence[str], *, exclusive: bool = False) -> None:
        """``exclusive``: create the file, never open an existing one or follow a symlink
        (``FileExistsError``, or ``OSError`` for a symlink, if something is there)."""
        self.path = Path(path)
        self.names = list(names)
        self.rows = 0
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if exclusive:
            fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o666)
            self._f: IO[str] = os.fdopen(fd, "w", encoding=TEXT_ENCODING, errors=TEXT_ERRORS, newline="")
        else:
            self._f = open(self.path, "w", encoding=TEXT_ENCODING, errors=TEXT_ERRORS, newline="")
        self._f.write(",".join(self.names) + "\n")

    def write(self, block: np.ndarray, text: Sequence[str] | None = None) -> None:
        """Write rows; ``text``: one more (last) column, one string per row, written as it is
        (the caller keeps commas and line breaks out of it, so the file stays a plain CSV that
        ``numpy.loadtxt`` reads with ``usecols``)."""
        if block.size == 0:
            return
        rows = np.atleast_2d(block)
        if text is None:
            np.savetxt(self._f, rows, delimiter=",", fmt="%.10g")
        else:
            self._f.write("".join(",".join(f"{x:.10g}" for x in r) + "," + t + "\n" for r, t in zip(rows.tolist(), text)))
        self._f.flush()
        self.rows += rows.shape[0]

    def close(self) -> None:
        if not self._f.closed:
            self._f.close()

    def __enter__(self) -> "CsvRecorder":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def versions() -> dict[str, str]:
    import numba
    import scipy

    return {
        "ftelab": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
    }


def write_sidecar(csv_path: Path, content: dict[str, Any]) -> Path:
    """Write the JSON sidecar of a recording (atomically: a reader or a crash never sees half a
    file); returns its path."""
    path = Path(csv_path).with_suffix(".json")
    doc = {"created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"), "versions": versions()}
    doc.update(content)
    tmp = path.with_name(path.name + ".tmp")
    tmp.unlink(missing_ok=True)  # one left by a crash (or a symlink: removed, never followed)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o666)
    with os.fdopen(fd, "w", encoding=TEXT_ENCODING) as f:
        f.write(json.dumps(doc, indent=2, default=_jsonable) + "\n")
    os.replace(tmp, path)
    return path


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")
