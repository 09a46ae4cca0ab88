"""X-Plane's UDP messages as frozen dataclasses that check themselves (no I/O, no encoding).

Every message validates on construction (a :class:`~xplane.errors.CodecError` names the field),
so an instance is always encodable.  Field units are X-Plane's and carried in the field names
(``lat_deg``, ``psi_true_deg``, ``ele_msl_m``): these values live only at the edge, the codec.

float32: fields X-Plane sends as XFLT (``Dref.value``, RREF reply values, DATA values, the VEHX
angles, the RPOS floats) hold the float32 nearest the value given (IEEE round-to-nearest-even, as
``struct`` packs), so ``decode(encode(m)) == m`` for every message ``m`` (NaN aside: NaN != NaN),
and a message decoded from a datagram re-encodes to the same field bytes.  XDOB fields (VEHX
lat/lon/elevation, RPOS lon/lat/elevation) are doubles and exact.  A finite value beyond float32's
range is refused; inf and NaN pass through (X-Plane may send them).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import Any, Union

from xplane.errors import CodecError
from xplane.facts import fact

DREF_NAME_BYTES = 500
RREF_NAME_BYTES = 400
ALRT_LINE_BYTES = 240
ALRT_LINES = 4
CMND_MAX_BYTES = 500  # S9 pads CMND to 500 bytes; no command path is longer
BECN_NAME_MAX_BYTES = 500  # becn_struct's computer_name[strDIM], strDIM = 500 (S4)
DATA_VALUES = 8
MAX_DATA_INDEX = 999  # our bound: X-Plane's DATA rows number 0..~200; an index packed as a float reads as ~1e9
MAX_AIRCRAFT = 19  # VEHX p: 0 = own aircraft, 1..19 = the others (S1)
NO_CHANGE = -999.0  # DATA input: "leave this value alone / give it back to X-Plane" (S1, S2)
INT32 = (-(2**31), 2**31 - 1)
_F32 = struct.Struct("<f")


def _int(where: str, v: Any, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise CodecError(f"{where} must be an integer, got {v!r}")
    if not lo <= v <= hi:
        raise CodecError(f"{where} = {v} is outside {lo}..{hi}")
    return int(v)


def f32(v: float) -> float:
    """``v`` rounded to the nearest float32 (what X-Plane receives for an XFLT field)."""
    return float(_F32.unpack(_F32.pack(v))[0])


def _float32(where: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise CodecError(f"{where} must be a number, got {v!r}")
    try:
        return f32(float(v))
    except (OverflowError, struct.error):
        raise CodecError(f"{where} = {v!r} is beyond float32's range") from None


def _float64(where: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise CodecError(f"{where} must be a number, got {v!r}")
    try:
        return float(v)
    except OverflowError:
        raise CodecError(f"{where} = {v!r} is beyond float64's range") from None


def _path(where: str, v: Any, max_bytes: int) -> str:
    """A dataref or command path: 1..max_bytes printable ASCII characters, no spaces."""
    if not isinstance(v, str):
        raise CodecError(f"{where} must be a string, got {v!r}")
    if not v:
        raise CodecError(f"{where} is empty")
    if len(v) > max_bytes:
        raise CodecError(f"{where} is {len(v)} characters long; at most {max_bytes} fit")
    bad = next((c for c in v if not "\x21" <= c <= "\x7e"), None)
    if bad is not None:
        raise CodecError(f"{where} {v[:60]!r} holds {bad!r}: only printable ASCII without spaces is allowed")
    return v


def _text(where: str, v: Any, max_bytes: int) -> str:
    """Free text (UTF-8, no NUL) of at most ``max_bytes`` bytes."""
    if not isinstance(v, str):
        raise CodecError(f"{where} must be a string, got {v!r}")
    if "\0" in v:
        raise CodecError(f"{where} holds a NUL character")
    try:
        n = len(v.encode("utf-8"))
    except UnicodeEncodeError:
        raise CodecError(f"{where} is not encodable as UTF-8") from None
    if n > max_bytes:
        raise CodecError(f"{where} is {n} bytes long; at most {max_bytes} fit")
    return v


def _set(obj: Any, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


# ----------------------------------------------------------------------------------------- RREF
@dataclass(frozen=True, slots=True)
class RrefRequest:
    """Ask X-Plane to send ``dataref`` (an ``[i]`` suffix picks an array element) ``freq_hz``
    times a second, tagged with ``index``; ``freq_hz = 0`` stops it.  413 bytes."""

    freq_hz: int
    index: int
    dataref: str

    def __post_init__(self) -> None:
        _int("RREF freq_hz", self.freq_hz, 0, INT32[1])
        _int("RREF index", self.index, *INT32)
        _path("RREF dataref", self.dataref, RREF_NAME_BYTES - 1)


@dataclass(frozen=True, slots=True)
class RrefReply:
    """X-Plane's answer: (index, value) pairs, values always float32 "even for ints" (S1); 1..183 pairs."""

    values: tuple[tuple[int, float], ...]

    def __post_init__(self) -> None:
        if not isinstance(self.values, (tuple, list)):
            raise CodecError(f"RREF reply values must be a sequence of (index, value) pairs, got {self.values!r}")
        limit = fact("max_rref_pairs")
        if not 1 <= len(self.values) <= limit:
            raise CodecError(f"RREF reply has {len(self.values)} pairs; X-Plane sends 1..{limit}")
        out = []
        for k, pair in enumerate(self.values):
            if not isinstance(pair, (tuple, list)) or len(pair) != 2:
                raise CodecError(f"RREF reply pair {k} must be (index, value), got {pair!r}")
            out.append((_int(f"RREF reply index {k}", pair[0], *INT32), _float32(f"RREF reply value {k}", pair[1])))
        _set(self, "values", tuple(out))


# ----------------------------------------------------------------------------------------- DREF
@dataclass(frozen=True, slots=True)
class Dref:
    """Set ``dataref`` (``path[i]`` for one array element) to ``value`` (float32); 509 bytes.  X-Plane
    sends the same layout ('DREF+') as its dataref output."""

    value: float
    dataref: str

    def __post_init__(self) -> None:
        _set(self, "value", _float32("DREF value", self.value))
        _path("DREF dataref", self.dataref, DREF_NAME_BYTES - 1)


# ----------------------------------------------------------------------------------------- DATA
@dataclass(frozen=True, slots=True)
class DataRow:
    """One DATA record: the row index and its 8 floats (``NO_CHANGE`` = -999 leaves a value alone on input)."""

    index: int
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        _int("DATA row index", self.index, 0, MAX_DATA_INDEX)
        if not isinstance(self.values, (tuple, list)) or len(self.values) != DATA_VALUES:
            raise CodecError(f"DATA row {self.index} needs {DATA_VALUES} values, got {self.values!r}")
        _set(self, "values", tuple(_float32(f"DATA row {self.index} value {k}", v) for k, v in enumerate(self.values)))


@dataclass(frozen=True, slots=True)
class Data:
    """One or more DATA rows (X-Plane sends the rows ticked for UDP, several per datagram, sorted)."""

    rows: tuple[DataRow, ...]

    def __post_init__(self) -> None:
        if not isinstance(self.rows, (tuple, list)) or not self.rows:
            raise CodecError("DATA needs at least one row")
        if not all(isinstance(r, DataRow) for r in self.rows):
            raise CodecError("DATA rows must be DataRow instances")
        _set(self, "rows", tuple(self.rows))


@dataclass(frozen=True, slots=True)
class _Selection:
    indices: tuple[int, ...]

    def __post_init__(self) -> None:
        name = type(self).__name__.upper()
        if not isinstance(self.indices, (tuple, list)) or not self.indices:
            raise CodecError(f"{name} needs at least one DATA row index")
        _set(self, "indices", tuple(_int(f"{name} index {k}", i, 0, MAX_DATA_INDEX) for k, i in enumerate(self.indices)))


class Dsel(_Selection):
    """Start UDP output of these DATA rows."""

    __slots__ = ()


class Usel(_Selection):
    """Stop UDP output of these DATA rows."""

    __slots__ = ()


# ----------------------------------------------------------------------------------------- CMND
@dataclass(frozen=True, slots=True)
class Cmnd:
    """Run an X-Plane command, e.g. ``sim/operation/pause_toggle``."""

    command: str

    def __post_init__(self) -> None:
        _path("CMND command", self.command, CMND_MAX_BYTES)


# ----------------------------------------------------------------------------------- VEHX / VEHS
@dataclass(frozen=True, slots=True)
class _Pose:
    aircraft: int
    lat_deg: float
    lon_deg: float
    ele_msl_m: float
    psi_true_deg: float
    theta_deg: float
    phi_deg: float

    def __post_init__(self) -> None:
        name = type(self).__name__.upper()
        _int(f"{name} aircraft", self.aircraft, 0, MAX_AIRCRAFT)
        for f in ("lat_deg", "lon_deg", "ele_msl_m"):
            _set(self, f, _float64(f"{name} {f}", getattr(self, f)))
        for f in ("psi_true_deg", "theta_deg", "phi_deg"):
            _set(self, f, _float32(f"{name} {f}", getattr(self, f)))


class Vehx(_Pose):
    """Place aircraft ``aircraft`` (0 = own) and turn its physics off: X-Plane as a visual system.
    45 bytes: int32 p, float64 lat, lon, elevation (m MSL), float32 psi (true), theta, phi (deg)."""

    __slots__ = ()


class Vehs(_Pose):
    """As :class:`Vehx`, but moves the aircraft once and leaves its flight model running (XP12 doc, S3)."""

    __slots__ = ()


# ----------------------------------------------------------------------------------------- RPOS
@dataclass(frozen=True, slots=True)
class RposRequest:
    """Ask for RPOS replies ``rate_hz`` times a second (0 stops them), sent as NUL-terminated ASCII."""

    rate_hz: int

    def __post_init__(self) -> None:
        _int("RPOS rate_hz", self.rate_hz, 0, 99999)


RPOS_FLOATS = (
    "y_agl_m",
    "theta_deg",
    "psi_true_deg",
    "phi_deg",
    "vx_east_mps",
    "vy_up_mps",
    "vz_south_mps",
    "p_radps",
    "q_radps",
    "r_radps",
)


@dataclass(frozen=True, slots=True)
class RposReply:
    """X-Plane's position report, 69 bytes.  NB the order: lon before lat, theta before psi (S1, S2,
    S9); velocities in the OpenGL frame (x east, y up, z south); P, Q, R in rad/s."""

    lon_deg: float
    lat_deg: float
    ele_msl_m: float
    y_agl_m: float
    theta_deg: float
    psi_true_deg: float
    phi_deg: float
    vx_east_mps: float
    vy_up_mps: float
    vz_south_mps: float
    p_radps: float
    q_radps: float
    r_radps: float

    def __post_init__(self) -> None:
        for f in ("lon_deg", "lat_deg", "ele_msl_m"):
            _set(self, f, _float64(f"RPOS {f}", getattr(self, f)))
        for f in RPOS_FLOATS:
            _set(self, f, _float32(f"RPOS {f}", getattr(self, f)))


# ----------------------------------------------------------------------------------------- BECN
@dataclass(frozen=True, slots=True)
class Becn:
    """X-Plane's beacon (S1, S2, S4): beacon version major.minor (1.1 from XP10.40, 1.2 from 11.50
    adds the RakNet port), host (1 X-Plane, 2 PlaneMaker), version (xxyyzz, 104103 = 10.41r3), role
    (1 master, 2 external visual, 3 IOS), the port X-Plane listens on and the computer name."""

    major: int
    minor: int
    host: int
    version: int
    role: int
    port: int
    computer_name: str
    raknet_port: int | None = None

    def __post_init__(self) -> None:
        if _int("BECN major", self.major, 0, 255) != 1:
            raise CodecError(f"BECN major version {self.major}: only beacon 1.x has a known layout")
        _int("BECN minor", self.minor, 0, 255)
        _int("BECN host", self.host, *INT32)
        _int("BECN version", self.version, *INT32)
        _int("BECN role", self.role, 0, 2**32 - 1)
        _int("BECN port", self.port, 0, 65535)
        _text("BECN computer_name", self.computer_name, BECN_NAME_MAX_BYTES - 1)
        if self.minor >= 2:
            if self.raknet_port is None:
                raise CodecError(f"BECN 1.{self.minor} carries a RakNet port")
            _int("BECN raknet_port", self.raknet_port, 0, 65535)
        elif self.raknet_port is not None:
            raise CodecError(f"BECN 1.{self.minor} has no RakNet port (it came with 1.2)")

    @property
    def xplane_major(self) -> int:
        """10, 11, 12 ... from ``version`` (xxyyzz)."""
        return self.version // 10000


# ----------------------------------------------------------------------------------- ALRT, FAIL
@dataclass(frozen=True, slots=True)
class Alrt:
    """A pop-up message in X-Plane: four lines of at most 239 bytes (UTF-8); 965 bytes."""

    lines: tuple[str, str, str, str]

    def __post_init__(self) -> None:
        if not isinstance(self.lines, (tuple, list)) or len(self.lines) != ALRT_LINES:
            raise CodecError(f"ALRT needs {ALRT_LINES} lines, got {self.lines!r}")
        _set(self, "lines", tuple(_text(f"ALRT line {k}", s, ALRT_LINE_BYTES - 1) for k, s in enumerate(self.lines)))


@dataclass(frozen=True, slots=True)
class _FailureIndex:
    index: int

    def __post_init__(self) -> None:
        _int(f"{type(self).__name__.upper()} index", self.index, 0, 99999)


class Fail(_FailureIndex):
    """Fail system ``index`` = its position in X-Plane's failure list, from 0 (version-dependent:
    prefer DREF to the ``rel_*`` datarefs, see the catalogues)."""

    __slots__ = ()


class Reco(_FailureIndex):
    """Recover system ``index``."""

    __slots__ = ()


@dataclass(frozen=True, slots=True)
class Rese:
    """Recover every failed system (5 bytes, no payload)."""


Message = Union[RrefRequest, RrefReply, Dref, Data, Dsel, Usel, Cmnd, Vehx, Vehs, RposRequest, RposReply, Becn, Alrt, Fail, Reco, Rese]

__all__ = [
    "NO_CHANGE", "MAX_DATA_INDEX", "Message", "RrefRequest", "RrefReply", "Dref", "DataRow", "Data", "Dsel", "Usel", "Cmnd",
    "Vehx", "Vehs", "RposRequest", "RposReply", "Becn", "Alrt", "Fail", "Reco", "Rese", "f32",
]  # fmt: skip
