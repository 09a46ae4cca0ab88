"""Modal dialogs: help, confirmation, snapshot name and choice, manoeuvre, strip-chart channels.

Each returns its answer through ``dismiss`` (``None`` = cancelled); escape cancels every one.
"""

from __future__ import annotations

import math
from typing import Any, TypeVar

from rich.table import Table
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Grid, Horizontal, Vertical, VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Button, Input, Label, OptionList, Select, SelectionList, Static
from textual.widgets.button import ButtonVariant

from console.keys import KEYS, TABS, shown
from console.units import parse_number

T = TypeVar("T")
CANCEL: list[BindingType] = [Binding("escape", "cancel", "Cancel")]


class _Dialog(ModalScreen[T]):
    """A dialog that answers a ``T`` (None when cancelled)."""

    BINDINGS = CANCEL
    DEFAULT_CSS = """
    _Dialog { align: center middle; }
    _Dialog > Vertical {
        width: auto; max-width: 90%; height: auto; max-height: 90%; border: thick $accent; background: $surface; padding: 1 2;
    }
    _Dialog .title { text-style: bold; margin-bottom: 1; }
    _Dialog .buttons { height: auto; margin-top: 1; }
    _Dialog .buttons Button { margin-right: 2; }
    _Dialog .hint { color: $text-muted; }
    """

    def action_cancel(self) -> None:
        self.dismiss(None)


class SubmitDialog(_Dialog[dict[str, Any]]):
    """A form that returns :meth:`arguments` (the daemon command's, in SI) when its ``ok`` button,
    enter in a field or ctrl+s is pressed; a ValueError is shown in its ``#error`` Static and
    nothing is returned (nothing is sent)."""

    BINDINGS = [*CANCEL, Binding("ctrl+s", "ok", "OK", show=False)]

    def arguments(self) -> dict[str, Any]:
        raise NotImplementedError

    @staticmethod
    def buttons(ok: str, *, variant: ButtonVariant = "primary") -> Horizontal:
        """The ``ok`` button (its label ``ok``) and Cancel."""
        return Horizontal(
            Button(ok, id="ok", variant=variant, compact=True), Button("Cancel", id="cancel", compact=True), classes="buttons"
        )

    def action_ok(self) -> None:
        try:
            args = self.arguments()
        except ValueError as exc:
            self.query_one("#error", Static).update(f"{exc}; nothing was sent.")
            return
        self.dismiss(args)

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.stop()
        self.action_ok()

    def on_button_pressed(self, event: Button.Pressed) -> None:
        event.stop()
        if event.button.id == "ok":
            self.action_ok()
        else:
            self.dismiss(None)


class HelpDialog(_Dialog[None]):
    """Every key of :data:`console.keys.KEYS`, plus those of the screens."""

    SCREEN_KEYS = (
        ("tab / shift+tab", "move between fields and buttons"),
        ("enter", "press the focused button, submit a field; Failures: schedule the selected item"),
        ("up / down", "Failures: select an item of the catalogue"),
        ("tab, then arrows / PgDn", "Observer: move to the strip charts and scroll them (small terminals)"),
        ("ctrl+p", "command palette (every action by name)"),
        ("escape", "close a dialog"),
        ("left / right", "on the tab bar: previous / next screen"),
    )

    def compose(self) -> ComposeResult:
        tab = Table.grid(padding=(0, 2))
        tab.add_column(style="bold cyan", no_wrap=True)
        tab.add_column()
        tab.add_column(style="dim")
        for k in KEYS:
            if not k.screens:
                tab.add_row(shown(k), k.help, "instructor" if k.instructor else "")
        for tid, title in TABS:
            keys = [k for k in KEYS if tid in k.screens]
            if keys:
                tab.add_row("", "", "")
                tab.add_row("", f"[b]{title} screen[/b]", "")
                for k in keys:
                    tab.add_row(shown(k), k.help, "instructor" if k.instructor else "")
        tab.add_row("", "", "")
        tab.add_row("", "[b]Everywhere[/b]", "")
        for key, text in self.SCREEN_KEYS:
            tab.add_row(key, text, "")
        with Vertical():
            yield Label("ftelab console: keys", classes="title")
            with VerticalScroll():
                yield Static(tab)
            yield Label("Greyed keys need the instructor role and a live link.  escape closes.", classes="hint")


class ConfirmDialog(_Dialog[bool]):
    """Yes / no; ``y`` and ``n`` answer too."""

    BINDINGS = [*CANCEL, Binding("y", "answer(True)", "Yes"), Binding("n", "answer(False)", "No")]

    def __init__(self, title: str, text: str, *, yes: str = "Yes", danger: bool = False) -> None:
        super().__init__()
        self._title, self._text, self._yes, self._danger = title, text, yes, danger

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self._title, classes="title")
            yield Static(self._text)
            with Horizontal(classes="buttons"):
                yield Button(f"{self._yes} (y)", id="yes", variant="error" if self._danger else "primary")
                yield Button("No (n)", id="no")

    def action_answer(self, yes: bool) -> None:
        self.dismiss(yes)

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id == "yes")


class NameDialog(_Dialog[str]):
    """A name (by default letters, digits, - _ . as a snapshot name takes)."""

    def __init__(self, title: str, default: str, *, restrict: str = r"[A-Za-z0-9_.\-]*") -> None:
        super().__init__()
        self._title, self._default, self._restrict = title, default, restrict

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self._title, classes="title")
            yield Input(value=self._default, id="name", restrict=self._restrict, max_length=64)
            yield Label("enter saves, escape cancels", classes="hint")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        if event.value.strip():
            self.dismiss(event.value.strip())


class ChoiceDialog(_Dialog[str]):
    """Pick one of ``options`` ((label, value) pairs); enter picks the highlighted one."""

    def __init__(self, title: str, options: list[tuple[str, str]], *, empty: str) -> None:
        super().__init__()
        self._title, self._options, self._empty = title, options, empty

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self._title, classes="title")
            if self._options:
                yield OptionList(*(label for label, _ in self._options), id="choices")
                yield Label("enter picks, escape cancels", classes="hint")
            else:
                yield Label(self._empty)

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(self._options[event.option_index][1])


class ChannelsDialog(_Dialog[list[str]]):
    """Which strip-chart channels to plot: the fixed groups, then any signal of the catalogue (each
    in its FTE unit; ``console.panels.observer.ObserverPanel.channel_choices``).  Space toggles,
    enter applies."""

    BINDINGS = [*CANCEL, Binding("enter", "apply", "Apply", priority=True)]
    DEFAULT_CSS = """
    ChannelsDialog SelectionList { width: 64; height: auto; max-height: 70vh; }
    """

    def __init__(self, channels: list[tuple[str, str]], selected: set[str]) -> None:
        super().__init__()
        self._channels, self._selected = channels, selected

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label("Strip-chart channels (groups, then single signals)", classes="title")
            yield SelectionList[str](*((title, key, key in self._selected) for key, title in self._channels), id="groups")
            yield Label("space toggles, enter applies, escape cancels", classes="hint")

    def action_apply(self) -> None:
        chosen = self.query_one(SelectionList).selected
        self.dismiss(list(chosen) if chosen else None)


MANOEUVRE_CONTROLS = ("elevator", "aileron", "rudder")
MANOEUVRE_SHAPES = (("step", "step"), ("doublet", "doublet"), ("3-2-1-1", "3211"), ("pulse", "pulse"))


class ManoeuvreDialog(SubmitDialog):
    """A handling-qualities test input: control, shape, amplitude (deg), unit width (s), delay (s).
    Returns the ``manoeuvre`` command's arguments (SI)."""

    BINDINGS = [*SubmitDialog.BINDINGS, Binding("ctrl+j", "ok", "Inject", show=False)]
    DEFAULT_CSS = """
    ManoeuvreDialog Grid { grid-size: 2; grid-columns: 22 28; height: auto; grid-gutter: 0 1; }
    ManoeuvreDialog Grid Label { padding-top: 1; }
    ManoeuvreDialog #error { color: $error; }
    """

    def __init__(self, limits_deg: dict[str, tuple[float, float]]) -> None:
        super().__init__()
        self._limits = limits_deg

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label("Inject a manoeuvre", classes="title")
            with Grid():
                yield Label("Control")
                yield Select([(c, c) for c in MANOEUVRE_CONTROLS], value="elevator", allow_blank=False, id="control")
                yield Label("Shape")
                yield Select(list(MANOEUVRE_SHAPES), value="doublet", allow_blank=False, id="shape")
                yield Label("Amplitude (deg)")
                yield Input("2.0", type="number", id="amplitude")
                yield Label("Unit width (s)")
                yield Input("1.0", type="number", id="width")
                yield Label("Delay (s)")
                yield Input("0", type="number", id="delay")
            yield Static("", id="error")
            yield Label("Positive amplitude: trailing edge down (elevator: nose down; aileron: roll left;\n"
                        "rudder: yaw left). The input adds to the pilot's and the trim.", classes="hint")  # fmt: skip
            with Horizontal(classes="buttons"):
                yield Button("Inject", id="ok", variant="primary")
                yield Button("Cancel", id="cancel")

    def arguments(self) -> dict[str, Any]:
        control = str(self.query_one("#control", Select).value)
        shape = str(self.query_one("#shape", Select).value)
        amp = parse_number(self.query_one("#amplitude", Input).value, "amplitude")
        width = parse_number(self.query_one("#width", Input).value, "unit width")
        delay = parse_number(self.query_one("#delay", Input).value, "delay")
        lo, hi = self._limits.get(control, (-30.0, 30.0))
        if not (abs(amp) > 0.0 and lo <= amp <= hi and lo <= -amp <= hi):
            raise ValueError(f"amplitude must be non-zero and within the {control} travel, ±{min(-lo, hi):.1f} deg")
        if not 0.01 <= width <= 600.0:
            raise ValueError("unit width must be 0.01..600 s")
        if not 0.0 <= delay <= 3600.0:
            raise ValueError("delay must be 0..3600 s")
        return {"control": control, "shape": shape, "amplitude": math.radians(amp), "width_s": width, "delay_s": delay}
