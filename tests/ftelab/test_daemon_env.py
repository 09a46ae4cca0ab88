"""The daemon's failure and weather commands, through the client library against a real daemon on
the twin: arm/schedule/clear/list, events with their times, weather applied at once, gusts,
storms, presets, and bad specifications refused without changing anything."""

from __future__ import annotations

import math
import time

import pytest

from ftelab.client import Client, CommandError
from tests.ftelab.daemon_helpers import DaemonProcess

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("daemon_env"), "c310").wait_ready()
    yield d
    d.stop()


@pytest.fixture
def inst(daemon: DaemonProcess):  # type: ignore[no-untyped-def]
    with daemon.client("instructor") as c:
        c.command("reset")
        c.command("failure_clear_all")
        c.command("weather_preset", name="calm")
        c.command("freeze")
        yield c


def _signals(c: Client) -> dict[str, float]:
    c.subscribe(frames_hz=50.0)
    return next(c.frames(1))["signals"]


def test_catalogue_lists_failures_and_weather(daemon: DaemonProcess) -> None:
    """Oracle: docs/failures.md and docs/weather.md: the catalogue lists every failure id the twin
    offers (two engines, the surfaces, the split elevator, the instruments) with its modes and
    parameters, and every weather parameter with its unit and limits."""
    with daemon.client("observer") as c:
        cat = c.welcome["catalogue"]
    ids = {f["id"]: f for f in cat["failures"]}
    assert {
        "engine.1",
        "engine.2",
        "elevator",
        "elevator.left",
        "aileron",
        "rudder",
        "flaps",
        "pitot",
        "static",
        "attitude",
        "heading",
    } <= set(ids)
    assert ids["engine.1"]["system"] == "engines"
    assert [p["name"] for p in ids["engine.1"]["modes"]["power_loss"]] == ["percent"]
    assert {"calm", "moderate_turbulence", "crosswind_20kt", "storm"} <= set(cat["weather_presets"])
    assert cat["weather"], "the weather parameters are listed"


def test_schedule_fire_and_clear_with_events(inst: Client) -> None:
    """Oracle: the trigger contract: a failure scheduled 0.5 s ahead is armed (with its countdown),
    fires after 0.5 s of simulated time (an event at that time), shows in the frame header, and
    clears on command (another event); the engine's thrust goes to zero and comes back."""
    t0 = inst.command("status")["t_s"]
    res = inst.command("fail", id="engine.1", mode="flameout", after_s=0.5)
    assert res["armed"][0]["id"] == "engine.1" and res["armed"][0]["fires_in_s"] == pytest.approx(0.5, abs=0.01)
    inst.command("step", n=72)  # 0.6 s
    listing = inst.command("failures")
    assert [a["id"] for a in listing["active"]] == ["engine.1"] and not listing["armed"]
    inst.subscribe(frames_hz=50.0)
    frame = next(inst.frames(1))
    assert frame["failures"] == ["engine.1"] and frame["signals"]["thrust_1_n"] == 0.0
    ev = [e for e in inst.command("events", count=50)["events"] if e["kind"] == "failure"]
    fired = [e for e in ev if e["data"].get("what") == "failure_active"]
    assert fired and fired[-1]["t_s"] == pytest.approx(t0 + 0.5, abs=2 / 120)
    inst.command("failure_clear", id="engine.1")
    inst.command("step", n=12)
    assert _signals(inst)["thrust_1_n"] > 0.0
    ev = inst.command("events", count=20)["events"]
    assert any(e["kind"] == "failure" and e["data"].get("what") == "failure_cleared" for e in ev)


def test_bad_failures_are_refused_and_change_nothing(inst: Client) -> None:
    """Oracle: the bad-input rule: unknown ids, unknown modes, out-of-range values and a until
    before the start are refused with a message naming them; nothing is armed."""
    for args, words in (
        ({"id": "engine.7", "mode": "flameout"}, "engine.7"),
        ({"id": "engine.1", "mode": "explode"}, "mode"),
        ({"id": "engine.1", "mode": "power_loss", "percent": 150}, "percent"),
        ({"id": "engine.1", "mode": "flameout", "at_s": 50, "until_s": 10}, "until_s"),
        ({"id": "rudder", "mode": "jam", "wobble": 1}, "wobble"),
    ):
        with pytest.raises(CommandError, match=words):
            inst.command("fail", **args)
    listing = inst.command("failures")
    assert listing["armed"] == [] and listing["active"] == [] and "t_s" in listing
    with pytest.raises(CommandError, match="no active or armed"):
        inst.command("failure_clear", id="rudder")


def test_weather_applies_whole_and_refuses_bad_maps(inst: Client) -> None:
    """Oracle: docs/weather.md: a crosswind of 20 kt from 360 at every height gives a wind at the
    aircraft of 20 kt towards the south; a bad map (layers out of order, negative speed, unknown
    key) is refused naming the key, and the weather stays as it was."""
    kt = 0.514444
    inst.command(
        "weather",
        weather={"surface": {"from_deg": 0.0, "speed_kt": 20.0}, "layers": [{"alt_ft": 3000.0, "from_deg": 0.0, "speed_kt": 20.0}]},
    )
    inst.command("step", n=2)
    s = _signals(inst)
    assert s["wind_n_mps"] == pytest.approx(-20.0 * kt, abs=0.01) and abs(s["wind_e_mps"]) < 1e-6
    before = inst.command("weather_get")
    for bad, words in (
        ({"layers": [{"alt_ft": 3000.0, "from_deg": 0.0, "speed_kt": 5.0}, {"alt_ft": 1000.0, "from_deg": 0.0, "speed_kt": 5.0}]}, "layer"),
        ({"surface": {"from_deg": 0.0, "speed_kt": -3.0}}, "speed"),
        ({"turbulence": {"intensity": "apocalyptic"}}, "intensity"),
        ({"fog": 1}, "fog"),
    ):
        with pytest.raises(CommandError, match=words):
            inst.command("weather", weather=bad)
    assert inst.command("weather_get")["weather"] == before["weather"]


def test_gust_storm_and_presets(inst: Client, daemon: DaemonProcess) -> None:
    """Oracle: MIL-F-8785C 1-cosine gust: a 5 m/s vertical gust over 50 m reaches its amplitude
    after 50 m of flight (the 'full' shape then dies out); a microburst placed ahead produces a
    downdraft near its centre; a saved preset comes back by name."""
    inst.command("gust", amplitude_mps=5.0, length_m=50.0, axis="w")
    tas = _signals(inst)["tas_mps"]
    peak = 0.0
    for _ in range(int(2 * 50.0 / tas / (1 / 120)) // 6 + 4):
        inst.command("step", n=6)
        s = _signals(inst)
        peak = max(peak, math.hypot(s["wind_n_mps"], s["wind_e_mps"], s["wind_d_mps"]))
    assert peak == pytest.approx(5.0, rel=0.05)
    res = inst.command("storm", north_m=_signals(inst)["north_m"], east_m=_signals(inst)["east_m"], radius_m=1000.0, u_max_mps=20.0)
    assert res["storm"]["radius_m"] == 1000.0
    inst.command("step", n=2)
    assert _signals(inst)["wind_d_mps"] > 1.0  # downdraft at the centre (+ down)
    inst.command("storm", clear=True)
    inst.command("weather_preset", name="moderate_turbulence")
    inst.command("weather_save", name="my_card")
    inst.command("weather_preset", name="calm")
    assert "my_card" in inst.command("weather_get")["presets"]
    got = inst.command("weather_preset", name="my_card")
    assert got["weather"]["turbulence"]["intensity"] == "moderate"
    with pytest.raises(CommandError, match="bundled"):
        inst.command("weather_save", name="calm")
    with pytest.raises(CommandError, match="no weather preset"):
        inst.command("weather_preset", name="nope")


@pytest.mark.parametrize("name", ["é", "café", "a b", "x/y"])
def test_weather_save_refuses_a_name_the_presets_file_cannot_hold(inst: Client, name: str) -> None:
    """Oracle: the name check and the presets file agree: a name that is not ASCII letters,
    digits, _ or - is refused at the check as bad_args saying so (not a sim_error from the
    writer), and nothing is saved."""
    before = inst.command("weather_get")["presets"]
    with pytest.raises(CommandError) as err:
        inst.command("weather_save", name=name)
    assert err.value.code == "bad_args" and "ASCII letters, digits, _ and -" in err.value.message and repr(name) in err.value.message
    assert inst.command("weather_get")["presets"] == before


def test_observer_cannot_fail_or_change_the_weather(daemon: DaemonProcess) -> None:
    """Oracle: docs/protocol.md roles: failures and weather need the instructor role."""
    with daemon.client("observer") as c:
        with pytest.raises(CommandError, match="instructor"):
            c.command("fail", id="engine.1", mode="flameout")
        with pytest.raises(CommandError, match="instructor"):
            c.command("weather_preset", name="storm")
        assert "armed" in c.command("failures")
    time.sleep(0.01)
