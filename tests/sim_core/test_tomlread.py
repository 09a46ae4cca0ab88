"""The strict TOML reader (``sim_core.tomlread.Reader``) that profiles, scenarios, weather maps and
failure maps are read with."""

from __future__ import annotations

import math

import pytest

from sim_core.errors import ScenarioError
from sim_core.tomlread import Reader


def _reader(data: object) -> Reader:
    return Reader(data, "top", "file.toml", ScenarioError)


def test_choice_gives_the_choice_and_refuses_others() -> None:
    """Oracle: the documented contract (docs/scenarios.md, docs/profiles.md): a bad value is an
    error naming the file and the key path; a good one is returned as given."""
    r = _reader({"mode": "quaternion"})
    assert r.choice("mode", ("euler", "quaternion")) == "quaternion"
    assert _reader({}).choice("mode", ("euler", "quaternion"), "euler") == "euler"
    with pytest.raises(ScenarioError, match=r"file.toml: top.mode: 'x' is not one of 'euler', 'quaternion'"):
        _reader({"mode": "x"}).choice("mode", ("euler", "quaternion"))


def test_optional_quantities_and_vectors() -> None:
    """Oracle: NIST SP 811 (1 ft = 0.3048 m, 1 kt = 1852/3600 m/s) and the contract: absent is None,
    present is SI, two spellings of one quantity are refused."""
    r = _reader({"alt_ft": 1000.0, "wind_kt": [10.0, 0.0, 0.0]})
    assert r.optional_quantity("alt", "length") == pytest.approx(304.8, rel=1e-15)
    assert r.optional_quantity("tas", "speed") is None
    v = r.optional_vector("wind", "speed")
    assert v is not None and v[0] == pytest.approx(10.0 * 1852.0 / 3600.0, rel=1e-15)
    assert r.optional_vector("rates", "angular_rate") is None
    r.done()
    with pytest.raises(ScenarioError, match="give alt once, not as alt_m and alt_ft"):
        _reader({"alt_m": 1.0, "alt_ft": 1.0}).optional_quantity("alt", "length")


def test_read_optional_table() -> None:
    """Oracle: the contract: an absent optional table gives the default, a present one is read
    (and its unknown keys refused by its reader)."""
    r = _reader({"limits": {"vne_kt": 100.0}})
    assert math.isnan(r.read_optional("cruise", lambda t: 1.0, math.nan))

    def read(t: Reader) -> float:
        v = t.quantity("vne", "speed")
        t.done()
        return v

    assert r.read_optional("limits", read, 0.0) == pytest.approx(100.0 * 1852.0 / 3600.0)
    with pytest.raises(ScenarioError, match=r"top.limits: unknown key\(s\): extra"):
        _reader({"limits": {"vne_kt": 1.0, "extra": 2}}).read_optional("limits", read, 0.0)


def test_bounded_table_lists_and_string_lists() -> None:
    """Oracle: the contract: at most ``most`` tables (the error says how many and the limit), and
    a list of strings is exactly that (absent: empty)."""
    r = _reader({"layers": [{}, {}, {}], "notes": ["a", "b"]})
    assert len(r.tables("layers", most=3)) == 3
    with pytest.raises(ScenarioError, match=r"top.layers: 3 wind layers; at most 2 are allowed"):
        _reader({"layers": [{}, {}, {}]}).tables("layers", most=2, what="wind layers")
    assert r.strings("notes") == ("a", "b") and _reader({}).strings("notes") == ()
    with pytest.raises(ScenarioError, match=r"top.notes: expected a list of names"):
        _reader({"notes": ["a", 1]}).strings("notes", what="names")
