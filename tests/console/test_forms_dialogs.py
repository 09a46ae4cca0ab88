"""The console's dialogs from the keyboard, in process (the recorded F-16 stream; the commands a
dialog sends are recorded, not flown): the manoeuvre dialog remembers the last input for the
console session and takes fast typing into the right fields; every dialog fits 80x24 with its
buttons on screen; an observer's forms and dialogs take no edits.

Oracle: the issue's behaviour contract (issue 17: "The manoeuvre dialog remembers the last input;
fast typing never lands in the wrong field"; "scroll dialogs, keep the essentials on screen";
"make every instructor form read-only" for an observer), and the dialog's own SI conversion
(1 deg = pi/180 rad).
"""

from __future__ import annotations

import math
from typing import Any

import pytest
from textual import events
from textual.widgets import Button, Input, Select, Static

import console.app
from console.app import ConsoleApp
from console.dialogs import DialogFrame, ManoeuvreDialog, NameDialog
from console.forms import field_text
from console.panels.weather_dialogs import GustDialog, StormDialog
from console.session_dialogs import NoteDialog, RecordDialog, ResetDialog
from tests.console.recorded import RecordedLink
from tests.console.waiting import until


@pytest.fixture(autouse=True)
def quiet_timers(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(console.app, "NUMBERS_HZ", 1e-3)
    monkeypatch.setattr(console.app, "PLOTS_HZ", 1e-3)


class SentLink(RecordedLink):
    """The recorded stream; the flight commands are kept in ``sent`` and answered with an empty map."""

    def __init__(self, app: Any, *, role: str = "instructor") -> None:
        super().__init__(app, role=role)
        self.sent: list[tuple[str, dict[str, Any]]] = []

    async def command(self, name: str, /, **args: Any) -> dict[str, Any]:
        if name == "reset" and args.get("preview"):
            return {"discards": [{"what": w, "detail": f"{w} as changed"} for w in ("loading", "weather", "failures")]}
        if name in ("manoeuvre", "reset", "gust", "storm", "snapshot_save"):
            self.sent.append((name, args))
            return {}
        return await super().command(name, **args)


async def started(pilot: Any, app: ConsoleApp) -> None:
    await until(pilot, lambda: app.link.done.is_set() and app.store.catalogue != {} and app.store.latest is not None, "the stream")


def make_app(role: str = "instructor") -> tuple[ConsoleApp, SentLink]:
    app = ConsoleApp()
    link = SentLink(app, role=role)
    app.link = link
    return app, link


async def test_fast_typing_after_the_manoeuvre_key_lands_in_the_dialog() -> None:
    app, link = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await started(pilot, app)
        # no pause after m: the keys arrive while the dialog opens
        await pilot.press("m", "tab", "tab", "end", "ctrl+u", "3", "enter")
        await until(pilot, lambda: link.sent != [], "the manoeuvre sent")
        assert app.active_tab == "observer"  # "3" did not switch to the Views screen
        ((name, args),) = link.sent
        assert name == "manoeuvre" and args["amplitude"] == pytest.approx(math.radians(3.0))


def burst(app: ConsoleApp, *keys: str) -> None:
    """Keys as a fast typist, a paste or a bunching SSH link delivers them: all queued at once,
    none handled yet (Pilot's press waits for each key to be handled)."""
    for key in keys:
        app.post_message(events.Key(key, key if len(key) == 1 else None))


async def open_manoeuvre(pilot: Any, app: ConsoleApp) -> ManoeuvreDialog:
    await pilot.press("m")
    await until(pilot, lambda: isinstance(app.screen, ManoeuvreDialog) and app.focused is not None, "the manoeuvre dialog")
    assert app.focused.id == "control"  # its first field
    dialog = app.screen
    assert isinstance(dialog, ManoeuvreDialog)
    return dialog


async def test_a_burst_of_keys_in_a_dialog_lands_in_order() -> None:
    """Bound keys (tab, backspace, ctrl+u, enter) take effect where they were typed among the
    characters, not after them (Textual runs bound keys late: issue #6605)."""
    app, link = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await started(pilot, app)
        await open_manoeuvre(pilot, app)
        burst(app, "tab", "tab", "end", "ctrl+u", "3", "tab", "end", "backspace", "backspace", "backspace", "2", "enter")
        await until(pilot, lambda: link.sent != [], "the manoeuvre sent")
        ((name, args),) = link.sent
        assert name == "manoeuvre" and args["amplitude"] == pytest.approx(math.radians(3.0)) and args["width_s"] == 2.0
        await pilot.press("s")
        await until(pilot, lambda: isinstance(app.screen, NameDialog) and app.focused is not None, "the snapshot name dialog")
        burst(app, "ctrl+u", "a", "b", "backspace", "c", "enter")
        await until(pilot, lambda: len(link.sent) == 2, "the snapshot saved")
        assert link.sent[1] == ("snapshot_save", {"name": "ac"})


async def test_a_burst_of_keys_right_after_the_opening_key_lands_in_the_dialog() -> None:
    app, link = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await started(pilot, app)
        burst(app, "m", "tab", "tab", "end", "ctrl+u", "3", "enter")
        await until(pilot, lambda: link.sent != [], "the manoeuvre sent")
        assert link.sent[0][1]["amplitude"] == pytest.approx(math.radians(3.0))


async def test_the_manoeuvre_dialog_opens_on_the_last_input_of_the_session() -> None:
    app, link = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await started(pilot, app)
        dialog = await open_manoeuvre(pilot, app)
        dialog.query_one("#control", Select).value = "rudder"
        dialog.query_one("#shape", Select).value = "3211"
        for ident, text in (("amplitude", "-4.5"), ("width", "0.7"), ("delay", "2")):
            dialog.query_one(f"#{ident}", Input).value = text
        await pilot.press("ctrl+s")
        await until(pilot, lambda: link.sent != [], "the manoeuvre sent")
        assert link.sent[0][1] == {
            "control": "rudder",
            "shape": "3211",
            "amplitude": pytest.approx(math.radians(-4.5)),
            "width_s": 0.7,
            "delay_s": 2.0,
        }
        dialog = await open_manoeuvre(pilot, app)
        assert [field_text(dialog, f) for f in ("control", "shape", "amplitude", "width", "delay")] == [
            "rudder",
            "3211",
            "-4.5",
            "0.7",
            "2",
        ]
        await pilot.press("escape")  # cancelled: the memory stays the injected one
        await until(pilot, lambda: app.screen is app.screen_stack[0], "the dialog closed")
        await pilot.press("m", "ctrl+s")  # the same again, in two keys
        await until(pilot, lambda: len(link.sent) == 2, "the manoeuvre sent again")
        assert link.sent[1] == link.sent[0]
    app2, _ = make_app()  # another console session starts from the defaults
    async with app2.run_test(size=(80, 24)) as pilot:
        await started(pilot, app2)
        dialog = await open_manoeuvre(pilot, app2)
        assert [field_text(dialog, f) for f in ("control", "shape", "amplitude")] == ["elevator", "doublet", "2.0"]


def on_screen(app: ConsoleApp, widget: Any) -> bool:
    """The widget is drawn whole inside the terminal and inside its dialog's visible frame."""
    region = widget.region
    frame = widget.screen.query_one(DialogFrame).region
    return region.area > 0 and app.screen.region.contains_region(region) and frame.contains_region(region)


@pytest.mark.parametrize("size", [(80, 24), (80, 16)])
async def test_every_form_dialog_keeps_its_buttons_and_notes_on_screen(size: tuple[int, int]) -> None:
    app, _link = make_app()
    async with app.run_test(size=size) as pilot:
        await started(pilot, app)
        for keys, kind, note in (
            (("m",), ManoeuvreDialog, "trailing edge down"),
            (("6", "escape", "g"), GustDialog, "downdraft"),
            (("6", "escape", "b"), StormDialog, "places it"),
            (("x",), ResetDialog, "put back as it starts"),
            (("r",), RecordDialog, "daemon's machine"),
            (("n",), NoteDialog, "session log"),
        ):
            await pilot.press(*keys)
            await until(pilot, lambda kind=kind: isinstance(app.screen, kind) and app.focused is not None, kind.__name__)
            await pilot.pause()
            dialog = app.screen
            buttons = list(dialog.query(Button))
            assert buttons and all(on_screen(app, b) for b in buttons), (kind.__name__, size)
            if note is not None and size[1] >= 24:  # at 80x24 and larger the sign note is there too
                hint = next(w for w in dialog.query(".hint") if note in str(w.render()))
                assert on_screen(app, hint), (kind.__name__, size)
            for i in range(7):  # tab through every field: each one scrolls into view, the buttons stay
                await pilot.press("tab")
                focused = app.focused
                assert focused is not None and on_screen(app, focused), (kind.__name__, size, i, focused)
                assert all(on_screen(app, b) for b in buttons)
            await pilot.press("escape")
            await until(pilot, lambda: app.screen is app.screen_stack[0], "the dialog closed")


async def test_an_observer_cannot_edit_a_form_or_a_dialog() -> None:
    """Keys typed on an observer's Loading screen change no field (the screen keys of issue 17
    landed in a field); its forms say they are read-only; a dialog opened anyway sends nothing."""
    app, link = make_app("observer")
    async with app.run_test(size=(80, 24)) as pilot:
        await started(pilot, app)
        await pilot.press("4")
        loading = app.panels["loading"]
        await until(pilot, lambda: app.active_tab == "loading", "the Loading screen")
        before = {w.id: w.value for w in loading.query(Input)}
        assert before and all(w.disabled for w in loading.query(Input))
        await pilot.press("tab", "tab", "9", "9", "tab", "ctrl+u", "1", "ctrl+s")
        assert {w.id: w.value for w in loading.query(Input)} == before
        assert "observer: read-only" in str(loading.query_one("#load-state", Static).render())
        await pilot.press("6")
        env = app.panels["environment"]
        await until(pilot, lambda: env.daemon_weather is not None, "the daemon's weather")
        assert all(w.disabled for w in env.query("#env-body Input"))
        assert "observer: read-only" in str(env.state.render())
        app.push_screen(ManoeuvreDialog({}))  # no key opens it for an observer; were one to, it would send nothing
        await until(pilot, lambda: isinstance(app.screen, ManoeuvreDialog), "the dialog")
        await pilot.pause()
        dialog = app.screen
        assert all(w.disabled for w in dialog.query("Input, Select")) and dialog.query_one("#ok", Button).disabled
        assert any("observer: read-only" in str(w.render()) for w in dialog.query(".read-only"))
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert isinstance(app.screen, ManoeuvreDialog) and link.sent == []


@pytest.mark.parametrize(("screen", "first", "second"), [("6", "surface-from", "surface-speed"), ("4", "payload-0", "payload-1")])
async def test_a_burst_of_keys_in_a_screens_form_lands_in_order(screen: str, first: str, second: str) -> None:
    """A tab and the digits typed right behind it: the digits go to the next field (they were lost)."""
    app, _link = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await started(pilot, app)
        await pilot.press(screen)
        panel = app.panels["environment" if screen == "6" else "loading"]
        await until(pilot, lambda: not panel.query_one(f"#{first}", Input).disabled and panel.query(f"#{second}"), "the form")
        await until(pilot, lambda: getattr(panel, "daemon_weather", True) is not None, "the daemon's weather in the form")
        panel.query_one(f"#{first}", Input).focus()
        await pilot.pause()
        before = panel.query_one(f"#{first}", Input).value
        burst(app, "tab", "ctrl+u", "2", "5", "shift+tab", "end", "backspace", "8")
        await until(pilot, lambda: panel.query_one(f"#{first}", Input).value == before[:-1] + "8", "the first field edited")
        assert panel.query_one(f"#{second}", Input).value == "25"
