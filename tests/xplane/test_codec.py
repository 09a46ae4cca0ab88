"""The X-Plane codec: every message's exact layout and size (the byte tables of xplane-udp.md
section 2, rebuilt here with struct), round trips, fifth-byte tolerance, float32 rounding and the
refusal of malformed datagrams."""

from __future__ import annotations

import math
import struct

import pytest

from xplane import facts
from xplane.codec import Decoder, decode, encode
from xplane.errors import CodecError, XPlaneError
from xplane.messages import (
    NO_CHANGE,
    Alrt,
    Becn,
    Cmnd,
    Data,
    DataRow,
    Dref,
    Dsel,
    Fail,
    Reco,
    Rese,
    RposReply,
    RposRequest,
    RrefReply,
    RrefRequest,
    Usel,
    Vehs,
    Vehx,
    f32,
)

ROW = (1.5, -2.25, 0.0, NO_CHANGE, 3.0, -0.0, 1e-40, 12345.5)
SAMPLES = [
    (RrefRequest(freq_hz=20, index=7, dataref="sim/flightmodel/position/elevation"), "to_xplane", 413),
    (RrefRequest(freq_hz=0, index=-1, dataref="sim/flightmodel/engine/ENGN_thro[3]"), "to_xplane", 413),
    (RrefReply(values=((0, 1.0), (7, -2.5), (2**31 - 1, 1e30))), "from_xplane", 5 + 8 * 3),
    (Dref(value=0.5, dataref="sim/operation/override/override_planepath[0]"), "to_xplane", 509),
    (Dref(value=-13.25, dataref="sim/flightmodel/position/magnetic_variation[0]"), "from_xplane", 509),
    (Data(rows=(DataRow(index=17, values=ROW), DataRow(index=20, values=(0.0,) * 8))), "from_xplane", 5 + 36 * 2),
    (Data(rows=(DataRow(index=11, values=(0.2,) + (NO_CHANGE,) * 7),)), "to_xplane", 41),
    (Dsel(indices=(3, 17, 20)), "to_xplane", 5 + 4 * 3),
    (Usel(indices=(0,)), "to_xplane", 9),
    (Cmnd(command="sim/operation/pause_toggle"), "to_xplane", 5 + 26),
    (
        Vehx(aircraft=0, lat_deg=47.4343948, lon_deg=-122.305573, ele_msl_m=131.5, psi_true_deg=340.0, theta_deg=2.5, phi_deg=-10.0),
        "to_xplane",
        45,
    ),
    (Vehs(aircraft=19, lat_deg=-33.9, lon_deg=151.17, ele_msl_m=6.0, psi_true_deg=0.0, theta_deg=0.0, phi_deg=0.0), "to_xplane", 45),
    (RposRequest(rate_hz=60), "to_xplane", 5 + 3),
    (RposRequest(rate_hz=0), "to_xplane", 5 + 2),
    (
        RposReply(
            lon_deg=-122.3,
            lat_deg=47.4,
            ele_msl_m=131.5,
            y_agl_m=2.0,
            theta_deg=2.5,
            psi_true_deg=340.0,
            phi_deg=-1.0,
            vx_east_mps=1.0,
            vy_up_mps=-2.0,
            vz_south_mps=3.0,
            p_radps=0.01,
            q_radps=-0.02,
            r_radps=0.03,
        ),
        "from_xplane",
        69,
    ),  # fmt: skip
    (Becn(major=1, minor=1, host=1, version=104103, role=1, port=49000, computer_name="sim-pc"), "from_xplane", 21 + 6 + 1),
    (
        Becn(major=1, minor=2, host=1, version=120100, role=1, port=49000, computer_name="Flugsim Jürgen", raknet_port=49010),
        "from_xplane",
        21 + 15 + 1 + 2,
    ),
    (Alrt(lines=("ftelab", "engine 1 failed", "", "é" * 119)), "to_xplane", 965),
    (Fail(index=42), "to_xplane", 5 + 3),
    (Reco(index=0), "to_xplane", 5 + 2),
    (Rese(), "to_xplane", 5),
]


@pytest.mark.parametrize("msg, direction, size", SAMPLES, ids=lambda x: type(x).__name__ if not isinstance(x, (str, int)) else str(x))
def test_round_trip_with_exact_size(msg: object, direction: str, size: int) -> None:
    """Oracle: note section 2, 'Total bytes' column; decode(encode(m)) == m for float32-exact fields."""
    raw = encode(msg)  # type: ignore[arg-type]
    assert len(raw) == size
    assert raw[4:5] == b"\0"
    assert decode(raw, direction=direction) == msg  # type: ignore[arg-type]


def test_every_message_type_has_a_sample() -> None:
    """Oracle: the issue's list: RREF, DREF, DATA, DSEL/USEL, CMND, VEHX, RPOS, BECN, ALRT, FAIL/RECO."""
    from xplane.codec import _ENCODERS

    assert {type(m) for m, _d, _s in SAMPLES} == set(_ENCODERS)


def test_rref_request_layout() -> None:
    """Oracle: the note's layout and S4's struct.pack('<5sii400s', b'RREF\\x00', freq, idx, path)."""
    raw = encode(RrefRequest(freq_hz=5, index=9, dataref="sim/time/paused"))
    assert raw == struct.pack("<5sii400s", b"RREF\x00", 5, 9, b"sim/time/paused")


def test_dref_layout() -> None:
    """Oracle: S5's struct {char[5] 'DREF0'; float value; char name[500]} and the note: 509 bytes,
    name NUL-terminated and padded; X-Plane accepts byte 5 = '0' and space padding (S4)."""
    raw = encode(Dref(value=1.0, dataref="sim/operation/override/override_planepath[0]"))
    assert raw == b"DREF\0" + struct.pack("<f", 1.0) + b"sim/operation/override/override_planepath[0]".ljust(500, b"\0")
    spaced = b"DREF0" + struct.pack("<f", 2.0) + (b"sim/cockpit/switches/anti_ice_surf_heat_left\0").ljust(500, b" ")
    assert decode(spaced, direction="to_xplane") == Dref(value=2.0, dataref="sim/cockpit/switches/anti_ice_surf_heat_left")
    no_nul = b"DREF\0" + struct.pack("<f", 2.0) + b"sim/time/paused".ljust(500, b" ")
    assert decode(no_nul, direction="to_xplane").dataref == "sim/time/paused"  # type: ignore[union-attr]


def test_data_layout_int_index() -> None:
    """Oracle: note section 2 (S1, S2, S6): each record is int32 index + 8 float32; an index packed
    as a float (S3's variant) reads as ~1.1e9 and is refused."""
    raw = encode(Data(rows=(DataRow(index=20, values=(1.0,) * 8),)))
    assert raw == b"DATA\0" + struct.pack("<i8f", 20, *([1.0] * 8))
    as_float = b"DATA\0" + struct.pack("<f8f", 20.0, *([1.0] * 8))
    with pytest.raises(CodecError, match="row index"):
        decode(as_float, direction="from_xplane")


def test_vehx_layout_and_offsets() -> None:
    """Oracle: note section 2 (S1, S2): int32 p at 5, float64 lat/lon/ele at 9/17/25, float32 psi,
    theta, phi at 33/37/41; 45 bytes (XP11/12; XP10's VEH1 differs and is not implemented)."""
    m = Vehx(aircraft=0, lat_deg=47.5, lon_deg=-122.25, ele_msl_m=100.0, psi_true_deg=90.0, theta_deg=5.0, phi_deg=-15.0)
    raw = encode(m)
    assert len(raw) == 45 and raw[:5] == b"VEHX\0"
    assert struct.unpack_from("<i", raw, 5) == (0,)
    assert struct.unpack_from("<3d", raw, 9) == (47.5, -122.25, 100.0)
    assert struct.unpack_from("<3f", raw, 33) == (90.0, 5.0, -15.0)


def test_rpos_reply_order_lon_first_theta_before_psi() -> None:
    """Oracle: note section 2 (S1, S2, S9): lon, lat, ele (doubles), then y_agl, theta, psi, phi,
    vx, vy, vz, P, Q, R (floats): 69 bytes, header 'RPOS4' (S3)."""
    raw = b"RPOS4" + struct.pack("<3d10f", -122.0, 47.0, 100.0, 2.0, 3.0, 270.0, -4.0, 5.0, 6.0, 7.0, 0.5, 0.25, 0.125)
    m = decode(raw, direction="from_xplane")
    assert isinstance(m, RposReply)
    assert (m.lon_deg, m.lat_deg, m.ele_msl_m) == (-122.0, 47.0, 100.0)
    assert (m.y_agl_m, m.theta_deg, m.psi_true_deg, m.phi_deg) == (2.0, 3.0, 270.0, -4.0)
    assert (m.vx_east_mps, m.vy_up_mps, m.vz_south_mps, m.p_radps, m.q_radps, m.r_radps) == (5.0, 6.0, 7.0, 0.5, 0.25, 0.125)
    assert encode(m, version=11)[:5] == b"RPOS4"


def test_rpos_request_forms() -> None:
    """Oracle: S1: the rate as NUL-terminated ASCII; S3 packs it in a 10-byte field ('<4sx10s')."""
    assert encode(RposRequest(rate_hz=60)) == b"RPOS\x0060\x00"
    assert decode(struct.pack("<4sx10s", b"RPOS", b"60"), direction="to_xplane") == RposRequest(rate_hz=60)
    for bad in (b"RPOS\0", b"RPOS\0x1\0", b"RPOS\0-5\0", b"RPOS\0" + b"1" * 17):
        with pytest.raises(CodecError):
            decode(bad, direction="to_xplane")


def test_becn_layouts() -> None:
    """Oracle: S4's becn_struct ('<BBiiIH' at byte 5, then the NUL-terminated name) and S2's
    dissector (a uint16 RakNet port after the name when the version is 1.2)."""
    v11 = b"BECN\0" + struct.pack("<BBiiIH", 1, 1, 1, 104103, 1, 49000) + b"lab-pc\0"
    m = decode(v11, direction="from_xplane")
    assert m == Becn(major=1, minor=1, host=1, version=104103, role=1, port=49000, computer_name="lab-pc")
    assert isinstance(m, Becn) and m.xplane_major == 10
    v12 = b"BECN\0" + struct.pack("<BBiiIH", 1, 2, 1, 120100, 1, 49001) + b"lab-pc\0" + struct.pack("<H", 49010)
    m2 = decode(v12, direction="from_xplane")
    assert isinstance(m2, Becn) and m2.raknet_port == 49010 and m2.port == 49001 and m2.xplane_major == 12
    for bad in (
        v11[:-1],  # name not terminated
        v11 + b"\x01\x02",  # 1.1 has no RakNet port
        v12[:-1],  # half a RakNet port
        b"BECN\0" + struct.pack("<BBiiIH", 2, 0, 1, 120100, 1, 49000) + b"x\0",  # major 2: unknown layout
        v11[:20],
    ):
        with pytest.raises(CodecError):
            decode(bad, direction="from_xplane")


def test_alrt_layout() -> None:
    """Oracle: note section 2: four char[240] lines, 965 bytes."""
    raw = encode(Alrt(lines=("a", "b", "c", "d")))
    assert raw == b"ALRT\0" + b"".join(s.ljust(240, b"\0") for s in (b"a", b"b", b"c", b"d"))
    with pytest.raises(CodecError):
        Alrt(lines=("x" * 240, "", "", ""))
    with pytest.raises(CodecError):
        decode(b"ALRT\0" + b"x" * 960, direction="to_xplane")  # no terminators


def test_fail_reco_rese() -> None:
    """Oracle: note section 2: FAIL/RECO carry the ASCII failure number NUL-terminated; RESE nothing."""
    assert encode(Fail(index=12)) == b"FAIL\x0012\x00"
    assert encode(Reco(index=12)) == b"RECO\x0012\x00"
    assert encode(Rese()) == b"RESE\0"
    assert decode(b"FAIL\x0012", direction="to_xplane") == Fail(index=12)
    with pytest.raises(CodecError):
        decode(b"RESE\0\0", direction="to_xplane")


@pytest.mark.parametrize("fifth", [b"\0", b"0", b"@", b"*", b",", b"+", b"O", b"4", b"\xff"])
def test_the_fifth_byte_is_ignored(fifth: bytes) -> None:
    """Oracle: note section 1: X-Plane sends 'RREFO', 'RREF,', 'DATA@', 'DATA*', 'RPOS4', 'DREF+';
    clients send NUL or '0' (S5, S10): match on the first four bytes only."""
    for msg, direction, _size in SAMPLES:
        raw = encode(msg)  # type: ignore[arg-type]
        assert decode(raw[:4] + fifth + raw[5:], direction=direction) == msg  # type: ignore[arg-type]


@pytest.mark.parametrize("version", [10, 11, 12])
def test_encode_with_the_version_quirks(version: int) -> None:
    """Oracle: xplane/facts.py (note section 1 and the vectors): what X-Plane itself sends carries
    its fifth byte; what clients send carries NUL whatever the version."""
    assert encode(RrefReply(values=((1, 2.0),)), version=version)[:5] == b"RREF" + facts.header_byte("RREF", version)
    assert encode(Data(rows=(DataRow(index=3, values=(0.0,) * 8),)), version=version)[:5] == b"DATA" + facts.header_byte("DATA", version)
    assert encode(Dref(value=1.0, dataref="a/b"), version=version)[:5] == b"DREF+"
    assert encode(Cmnd(command="sim/none"), version=version)[:5] == b"CMND\0"
    assert encode(RrefRequest(freq_hz=1, index=1, dataref="a/b"), version=version)[:5] == b"RREF\0"
    assert {10: b"RREFO", 11: b"RREF,", 12: b"RREF,"}[version] == encode(RrefReply(values=((1, 2.0),)), version=version)[:5]
    with pytest.raises(CodecError):
        encode(Rese(), version=9)


def test_float32_rounding() -> None:
    """Oracle: IEEE 754 binary32 (round to nearest even, struct 'f'): XFLT fields hold the float32
    nearest the value; -0.0 and denormals survive; beyond float32's range is refused; doubles exact."""
    d = Dref(value=0.1, dataref="a/b")
    assert d.value == struct.unpack("<f", struct.pack("<f", 0.1))[0] == f32(0.1) != 0.1
    assert decode(encode(d), direction="to_xplane") == d
    assert math.copysign(1.0, Dref(value=-0.0, dataref="a/b").value) == -1.0
    tiny = struct.unpack("<f", b"\x09\x00\x00\x00")[0]
    assert encode(Dref(value=tiny, dataref="a/b"))[5:9] == b"\x09\x00\x00\x00"
    with pytest.raises(CodecError, match="float32"):
        Dref(value=1e39, dataref="a/b")
    assert math.isinf(Dref(value=math.inf, dataref="a/b").value)
    assert math.isnan(decode(encode(Dref(value=math.nan, dataref="a/b")), direction="to_xplane").value)  # type: ignore[union-attr]
    v = Vehx(aircraft=0, lat_deg=0.1, lon_deg=0.2, ele_msl_m=0.3, psi_true_deg=0.1, theta_deg=0.0, phi_deg=0.0)
    assert (v.lat_deg, v.lon_deg, v.ele_msl_m) == (0.1, 0.2, 0.3) and v.psi_true_deg == f32(0.1)


@pytest.mark.parametrize(
    "build",
    [
        lambda: RrefRequest(freq_hz=-1, index=0, dataref="a/b"),
        lambda: RrefRequest(freq_hz=1, index=2**31, dataref="a/b"),
        lambda: RrefRequest(freq_hz=1, index=0, dataref="x" * 400),
        lambda: RrefRequest(freq_hz=1, index=0, dataref=""),
        lambda: RrefRequest(freq_hz=1, index=0, dataref="sim/with space"),
        lambda: RrefRequest(freq_hz=1, index=0, dataref="sim/ünïcode"),
        lambda: RrefRequest(freq_hz=True, index=0, dataref="a/b"),
        lambda: RrefReply(values=()),
        lambda: RrefReply(values=tuple((i, 0.0) for i in range(184))),
        lambda: Dref(value="1", dataref="a/b"),
        lambda: Dref(value=1.0, dataref="y" * 500),
        lambda: DataRow(index=1000, values=(0.0,) * 8),
        lambda: DataRow(index=1, values=(0.0,) * 7),
        lambda: Data(rows=()),
        lambda: Dsel(indices=()),
        lambda: Usel(indices=(-1,)),
        lambda: Cmnd(command="c" * 501),
        lambda: Vehx(aircraft=20, lat_deg=0, lon_deg=0, ele_msl_m=0, psi_true_deg=0, theta_deg=0, phi_deg=0),
        lambda: Becn(major=1, minor=2, host=1, version=1, role=1, port=1, computer_name="x"),
        lambda: Becn(major=1, minor=1, host=1, version=1, role=1, port=70000, computer_name="x"),
        lambda: Alrt(lines=("a", "b", "c")),
        lambda: Fail(index=-1),
    ],
)
def test_bad_fields_are_codec_errors(build: object) -> None:
    """Oracle: the field sizes and ranges of note section 2: a field that cannot go on the wire."""
    with pytest.raises(CodecError):
        build()  # type: ignore[operator]


def test_codec_error_is_an_xplane_error() -> None:
    """Oracle: docs/architecture.md: one exception root per package."""
    assert issubclass(CodecError, XPlaneError)


@pytest.mark.parametrize(
    "raw, direction, match",
    [
        (b"", "from_xplane", "header"),
        (b"RREF", "from_xplane", "header"),
        (b"QQQQ\0", "to_xplane", "unknown"),
        (b"\xff\xfe\xfd\xfc\0abc", "to_xplane", "unknown"),
        (b"BECN\0" + b"\0" * 20, "to_xplane", "does not travel"),
        (b"CMND\0sim/x", "from_xplane", "does not travel"),
        (b"RREF\0" + b"\0" * 407, "to_xplane", "truncated"),
        (b"RREF\0" + b"\0" * 409, "to_xplane", "oversized"),
        (b"RREF,", "from_xplane", "no records"),
        (b"RREF," + b"\0" * 12, "from_xplane", "truncated or padded"),
        (b"RREF," + b"\0" * (8 * 184), "from_xplane", "at most 183"),
        (b"DATA*" + b"\0" * 35, "from_xplane", "truncated or padded"),
        (b"VEHX\0" + b"\0" * 41, "to_xplane", "oversized"),
        (b"RPOS4" + b"\0" * 63, "from_xplane", "truncated"),
        (b"CMND\0", "to_xplane", "no command"),
        (b"CMND\0" + b"c" * 501, "to_xplane", "oversized"),
        (b"DREF\0" + b"\0" * 504, "to_xplane", "empty"),
        (b"DREF\0" + b"\0" * 4 + b"n" * 500, "to_xplane", "not terminated"),
        (b"X" * 70000, "to_xplane", "oversized"),
    ],
    ids=lambda v: f"{v[:5]!r}+{len(v)}" if isinstance(v, bytes) else str(v),
)
def test_malformed_datagrams(raw: bytes, direction: str, match: str) -> None:
    """Oracle: note sections 2 and 9 (fixed lengths, record sizes, 183 pairs, directions)."""
    with pytest.raises(CodecError, match=match):
        decode(raw, direction=direction)  # type: ignore[arg-type]


def test_decode_arguments() -> None:
    """Oracle: the codec's contract: nothing but CodecError, even for a wrong call."""
    with pytest.raises(CodecError):
        decode("RREF,", direction="from_xplane")  # type: ignore[arg-type]
    with pytest.raises(CodecError):
        decode(b"RESE\0", direction="sideways")  # type: ignore[arg-type]
    assert decode(bytearray(b"RESE\0"), direction="to_xplane") == Rese()
    assert decode(memoryview(b"RESE\0"), direction="to_xplane") == Rese()
    with pytest.raises(CodecError):
        encode("RESE")  # type: ignore[arg-type]


def test_decoder_counts_and_drops() -> None:
    """Oracle: docs/architecture.md: a malformed packet is logged and dropped, never fatal."""
    dec = Decoder("from_xplane")
    good = encode(RrefReply(values=((1, 1.0),)), version=11)
    assert dec.feed(good) == [RrefReply(values=((1, 1.0),))]
    assert dec.feed(b"garbage") == []
    assert dec.feed(good + b"\0") == []
    assert (dec.accepted, dec.rejected) == (1, 2)
    assert isinstance(dec.last_error, CodecError)
    with pytest.raises(CodecError):
        Decoder("up")  # type: ignore[arg-type]


def test_rref_reply_of_183_pairs_fits_the_mtu() -> None:
    """Oracle: S1/S4: at most 183 pairs per reply, sized for a 1500-byte MTU (20 IP + 8 UDP)."""
    raw = encode(RrefReply(values=tuple((i, float(i)) for i in range(183))))
    assert len(raw) == 5 + 183 * 8 <= 1500 - 28
    assert len(decode(raw, direction="from_xplane").values) == 183  # type: ignore[union-attr]
