"""The session dialogs: reset (what it discards and what it keeps), recording (rate, channels,
columns) and a note at the current sim time.

Each returns the daemon command's arguments through ``dismiss`` (``None`` = cancelled), as
:class:`console.dialogs.SubmitDialog` does; a value the daemon would refuse is refused here first
with a message, and nothing is sent.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import Checkbox, Input, Label, Select, Static

from console.dialogs import DialogFrame, SubmitDialog
from console.forms import FieldInput, drop_down, form_row
from console.values import mapping

RESETTABLE = ("loading", "weather", "failures")
"""What a reset puts back to the scenario's initial condition unless the instructor keeps it
(the daemon's ``reset`` takes ``keep_<part>`` for each)."""


@dataclass
class ResetChoice:
    """What the instructor chose to keep at the last reset: the dialog offers the same next time
    (on an instructor station the choice is the instructor's, and it is usually the same all day)."""

    keep: set[str] = field(default_factory=set)


class ResetDialog(SubmitDialog):
    """Reset to the scenario's initial condition.  Opened at once; :meth:`show_discards` then lists
    the daemon's ``reset`` preview — the parts that differ from the initial condition, each
    ``{what, detail}`` in FTE units — with a *keep* box each.  Returns the ``reset`` command's
    arguments (not before the list is shown: a reset must not discard what nobody saw)."""

    DEFAULT_CSS = """
    ResetDialog > DialogFrame { width: 80; }
    ResetDialog #parts { height: auto; }
    ResetDialog .detail { color: $text-muted; padding-left: 4; }
    """

    def __init__(self, choice: ResetChoice, *, t_s: float | None) -> None:
        super().__init__()
        self._parts: list[tuple[str, str]] | None = None
        self._composed = False
        self._choice = choice
        self._t_s = t_s

    def compose(self) -> ComposeResult:
        now = f" (now t = {self._t_s:.1f} s)" if self._t_s is not None else ""
        with DialogFrame():
            yield Label("Reset to the initial condition", classes="title")
            yield Static(
                f"The flight{now} goes back to the scenario's initial position, speed and attitude "
                "(re-trimmed if the scenario trims); the simulated time restarts at 0.  Snapshots are kept."
            )
            with Vertical(id="parts"):
                yield Static("Asking the daemon what a reset would put back…", id="asking")
            yield Static("Ticked: kept; unticked: put back as it starts.  tab, space tick; Reset or ctrl+s resets.", classes="hint")
            yield Static("", id="error")
            yield self.buttons("Reset", variant="error")

    def on_mount(self) -> None:
        self.query_one("#ok").focus()  # enter resets once the list is shown; a box is one tab away
        self._composed = True
        if self._parts is not None:  # the daemon answered before the dialog was up
            self.call_later(self._show_parts)

    async def show_discards(self, discards: Sequence[object]) -> None:
        """The daemon's preview: a keep box for each part it would put back (each part once)."""
        parts: dict[str, str] = {}
        for d in map(mapping, discards):
            what = str(d.get("what"))
            if what in RESETTABLE and what not in parts:
                parts[what] = str(d.get("detail", ""))
        self._parts = list(parts.items())
        if self._composed:
            await self._show_parts()

    async def _show_parts(self) -> None:
        assert self._parts is not None
        box = self.query_one("#parts", Vertical)
        await box.remove_children()
        if not self._parts:
            await box.mount(Static("Loading, weather and failures are as the scenario starts: nothing else is lost."))
        for what, detail in self._parts:
            keep = what in self._choice.keep
            await box.mount(
                Checkbox(f"keep the {what}", value=keep, id=f"keep-{what}", compact=True),
                Static(_fate(keep, detail), id=f"fate-{what}", classes="detail"),
            )
        self.query_one("#error", Static).update("")

    def on_checkbox_changed(self, event: Checkbox.Changed) -> None:
        """Say in words what happens to the part (a tick's colour alone is easy to misread over SSH)."""
        what = (event.checkbox.id or "").removeprefix("keep-")
        detail = dict(self._parts or []).get(what)
        if detail is not None:
            self.query_one(f"#fate-{what}", Static).update(_fate(event.value, detail))

    def arguments(self) -> dict[str, Any]:
        if self._parts is None:
            raise ValueError("still asking the daemon what a reset would put back; reset once it is listed")
        keep = {what for what, _ in self._parts if self.query_one(f"#keep-{what}", Checkbox).value}
        self._choice.keep = keep | (self._choice.keep - {w for w, _ in self._parts})
        return {f"keep_{what}": True for what in sorted(keep)}


def _fate(keep: bool, detail: str) -> str:
    return f"KEPT as now: {detail}" if keep else f"PUT BACK; now: {detail}"


RATES_HZ: tuple[tuple[str, float | None], ...] = (
    ("every physics step", None),
    ("50 Hz", 50.0),
    ("20 Hz", 20.0),
    ("10 Hz", 10.0),
    ("1 Hz", 1.0),
)
CHANNEL_SETS = (("all signals", "all"), ("what the strip charts plot", "charts"))


class RecordDialog(SubmitDialog):
    """Start a recording on the daemon's machine: the rate, the channels (all, or the strip charts'),
    FTE-unit columns beside the SI ones, an event column, and an optional file name.  Returns the
    ``record_start`` command's arguments."""

    DEFAULT_CSS = """
    RecordDialog > DialogFrame { width: 72; }
    RecordDialog .frow Input, RecordDialog .frow Select { width: 40; }
    """

    def __init__(self, chart_signals: Sequence[str], last: dict[str, Any] | None = None) -> None:
        super().__init__()
        self._chart_signals = list(chart_signals)
        self._last = last if last is not None else {}

    def compose(self) -> ComposeResult:
        last = self._last
        with DialogFrame():
            yield Label("Start a recording", classes="title")
            yield form_row("Rate", drop_down([(t, str(i)) for i, (t, _) in enumerate(RATES_HZ)], str(last.get("rate", 2)), id="rate"))
            yield form_row("Channels", drop_down(list(CHANNEL_SETS), str(last.get("channels", "all")), id="channels"))
            name = FieldInput("", placeholder="default: <aircraft>-<time>.csv", id="name", max_length=64, compact=True)
            name.restrict = r"[A-Za-z0-9_.\-]*"  # what the daemon takes as a file name
            yield form_row("File name", name)
            yield Checkbox("FTE-unit columns too (ft, kt, deg, fpm)", value=bool(last.get("fte_units", True)), id="fte", compact=True)
            yield Checkbox(
                "an event column (commands, failures, alarms, notes)", value=bool(last.get("events", True)), id="events", compact=True
            )
            yield Static("Written on the daemon's machine, in its recordings directory; the notice gives the full path.", classes="hint")
            yield Static("", id="error")
            yield self.buttons("Record")

    def on_mount(self) -> None:
        self.query_one("#ok").focus()

    def arguments(self) -> dict[str, Any]:
        rate_index = int(str(self.query_one("#rate", Select).value))
        channels = str(self.query_one("#channels", Select).value)
        args: dict[str, Any] = {
            "fte_units": self.query_one("#fte", Checkbox).value,
            "events": self.query_one("#events", Checkbox).value,
        }
        rate = RATES_HZ[rate_index][1]
        if rate is not None:
            args["rate_hz"] = rate
        if channels == "charts":
            if not self._chart_signals:
                raise ValueError("the strip charts plot nothing: pick all signals")
            args["channels"] = list(self._chart_signals)
        name = self.query_one("#name", Input).value.strip()
        if name:
            args["path"] = name
        self._last.clear()
        self._last.update(rate=rate_index, channels=channels, fte_units=args["fte_units"], events=args["events"])
        return args


NOTE_MAX = 500


class NoteDialog(SubmitDialog):
    """A note typed by the FTE, stamped by the daemon with the sim time: it goes to every console's
    event log, the session test log and the recordings' sidecars.  Returns the ``note`` arguments."""

    DEFAULT_CSS = """
    NoteDialog Input { width: 70; max-width: 100%; }
    NoteDialog #error { color: $error; }
    """

    def __init__(self, t_s: float | None) -> None:
        super().__init__()
        self._t_s = t_s

    def compose(self) -> ComposeResult:
        at = f"t = {self._t_s:.1f} s" if self._t_s is not None else "the current sim time"
        with DialogFrame():
            yield Label(f"Note at {at}", classes="title")
            yield FieldInput("", placeholder="what you saw, e.g. PIO tendency after the doublet", id="text", max_length=NOTE_MAX)
            yield Static("enter adds it to the session log, escape cancels", classes="hint")
            yield Static("", id="error")
            yield self.buttons("Add note")

    def on_mount(self) -> None:
        self.query_one("#text").focus()

    def arguments(self) -> dict[str, Any]:
        text = " ".join(self.query_one("#text", Input).value.split())
        if not text:
            raise ValueError("the note is empty")
        if not text.isprintable():
            raise ValueError("the note holds characters that cannot be printed")
        return {"text": text}
