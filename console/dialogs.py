"""Modal dialogs: help, confirmation, snapshot name and choice, manoeuvre, strip-chart channels.

Each returns its answer through ``dismiss`` (``None`` = cancelled); escape cancels every one.

Every dialog takes the keys typed while it opens: a fast typist's (or a paste's) keys after the
key that opened it land in its fields, in order, never in the screen behind it.  The forms among
them scroll in a :class:`DialogFrame` whose buttons stay on screen at 80x24; an observer's console
shows them read-only.
"""

from __future__ import annotations

import math
import weakref
from typing import Any, TypeVar

from rich.table import Table
from textual import events, on
from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.message import Message
from textual.screen import ModalScreen
from textual.widget import Widget
from textual.widgets import Button, Input, Label, OptionList, SelectionList, Static
from textual.widgets.button import ButtonVariant

from console.forms import FIELD_KEYS, READ_ONLY_NOTE, FieldInput, drop_down, field_text, form_row, read_only
from console.keys import KEYS, TABS, shown
from console.units import parse_number

T = TypeVar("T")
CANCEL: list[BindingType] = [Binding("escape", "cancel", "Cancel")]


class DialogFrame(VerticalScroll, can_focus=False):
    """A dialog's frame that scrolls its fields (to the focused one) when the terminal is too
    small for them, its ``.buttons`` row docked at the bottom, always on screen."""


class _Opened(Message):
    """A dialog's note to itself, posted once its first field has the focus: the keys that reach
    the dialog itself before it came while the dialog was opening."""


class _Dialog(ModalScreen[T]):
    """A dialog that answers a ``T`` (None when cancelled).

    A key pressed right after the one that opened the dialog reaches the app before the dialog
    has a focused field; the app hands it to the dialog screen itself.  The dialog gives the
    focus to its first field as soon as it is mounted and hands such keys back to the app, in
    their order, so that each lands where it would have landed had the FTE typed slowly."""

    BINDINGS = [*CANCEL, *FIELD_KEYS]
    DEFAULT_CSS = """
    _Dialog { align: center middle; }
    _Dialog > Vertical, _Dialog > DialogFrame {
        width: auto; max-width: 90%; height: auto; max-height: 90%; border: thick $accent; background: $surface; padding: 1 2;
    }
    _Dialog .title { text-style: bold; margin-bottom: 1; }
    _Dialog .buttons { height: auto; margin-top: 1; }
    _Dialog > DialogFrame > .buttons { dock: bottom; }
    _Dialog .buttons Button { margin-right: 2; }
    _Dialog .hint { color: $text-muted; }
    _Dialog .read-only { color: $text; background: $accent; text-style: bold; }
    """
    _opening = True

    def on_mount(self) -> None:
        if self.focused is None and self.focus_chain:  # a subclass's on_mount may have chosen another field
            self.set_focus(self.focus_chain[0])
        self.post_message(_Opened())

    def on_key(self, event: events.Key) -> None:
        if self._opening:  # typed while the dialog opened: to the app again, now that a field has the focus
            event.stop()
            event.prevent_default()
            self.app.post_message(events.Key(event.key, event.character))

    @on(_Opened)
    def _opened(self) -> None:
        self._opening = False

    def action_cancel(self) -> None:
        self.dismiss(None)


class SubmitDialog(_Dialog[dict[str, Any]]):
    """A form that returns :meth:`arguments` (the daemon command's, in SI) when its ``ok`` button,
    enter in a field or ctrl+s is pressed; a ValueError is shown in its ``#error`` Static and
    nothing is returned (nothing is sent).  In an observer's console its fields and its ``ok``
    button are disabled and it says so (an observer cannot change the flight)."""

    BINDINGS = [*_Dialog.BINDINGS, Binding("ctrl+s", "ok", "OK", show=False)]
    DEFAULT_CSS = """
    SubmitDialog .frow { height: 1; }
    SubmitDialog .frow Label { width: 22; }
    SubmitDialog .frow Input { width: 1fr; }
    SubmitDialog .frow Select { width: 1fr; }
    SubmitDialog .frow Label.unit, SubmitDialog .frow Select.unit { width: 12; margin-left: 1; }
    SubmitDialog #error { color: $error; height: auto; }
    """

    def on_mount(self) -> None:
        if read_only(self.app):
            for w in self.query("Input, Select, #ok"):
                w.disabled = True
            frame: Widget | None = next(iter(self.query(DialogFrame)), None) or next(iter(self.query(Vertical)), None)
            if frame is not None:
                frame.mount(Label(f" {READ_ONLY_NOTE}: nothing can be sent from this console ", classes="read-only"), before=0)

    def arguments(self) -> dict[str, Any]:
        raise NotImplementedError

    @staticmethod
    def buttons(ok: str, *, variant: ButtonVariant = "primary") -> Horizontal:
        """The ``ok`` button (its label ``ok``) and Cancel."""
        return Horizontal(
            Button(ok, id="ok", variant=variant, compact=True), Button("Cancel", id="cancel", compact=True), classes="buttons"
        )

    def action_ok(self) -> None:
        if read_only(self.app):
            return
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
            yield Label("Greyed: needs the instructor role and a live link. esc closes.", classes="hint")


class ConfirmDialog(_Dialog[bool]):
    """Yes / no; ``y`` and ``n`` answer too."""

    BINDINGS = [*_Dialog.BINDINGS, Binding("y", "answer(True)", "Yes"), Binding("n", "answer(False)", "No")]

    def __init__(self, title: str, text: str, *, yes: str = "Yes", danger: bool = False) -> None:
        super().__init__()
        self._title, self._text, self._yes, self._danger = title, text, yes, danger

    def compose(self) -> ComposeResult:
        with DialogFrame():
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
            yield FieldInput(value=self._default, id="name", restrict=self._restrict, max_length=64)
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
MANOEUVRE_FIELDS = ("control", "shape", "amplitude", "width", "delay")
MANOEUVRE_DEFAULTS = {"control": "elevator", "shape": "doublet", "amplitude": "2.0", "width": "1.0", "delay": "0"}
_LAST_MANOEUVRE: weakref.WeakKeyDictionary[App[Any], dict[str, str]] = weakref.WeakKeyDictionary()
"""The last manoeuvre injected from each console app (one FTE session): the dialog opens on it,
as the FTE repeats a doublet or changes one number of it."""


class ManoeuvreDialog(SubmitDialog):
    """A handling-qualities test input: control, shape, amplitude (deg), unit width (s), delay (s).
    Returns the ``manoeuvre`` command's arguments (SI); opens on the last one injected from this
    console (:data:`_LAST_MANOEUVRE`)."""

    BINDINGS = [*SubmitDialog.BINDINGS, Binding("ctrl+j", "ok", "Inject", show=False)]
    DEFAULT_CSS = """
    ManoeuvreDialog > DialogFrame { width: 64; }
    ManoeuvreDialog .frow Input, ManoeuvreDialog .frow Select { width: 24; }
    ManoeuvreDialog .frow Label.unit { width: 6; }
    """

    def __init__(self, limits_deg: dict[str, tuple[float, float]]) -> None:
        super().__init__()
        self._limits = limits_deg

    def compose(self) -> ComposeResult:
        last = {**MANOEUVRE_DEFAULTS, **_LAST_MANOEUVRE.get(self.app, {})}
        with DialogFrame():
            yield Label("Inject a manoeuvre", classes="title")
            yield form_row("Control", drop_down([(c, c) for c in MANOEUVRE_CONTROLS], last["control"], id="control"))
            yield form_row("Shape", drop_down(list(MANOEUVRE_SHAPES), last["shape"], id="shape"))
            yield form_row(
                "Amplitude", FieldInput(last["amplitude"], type="number", compact=True, id="amplitude"), Label("deg", classes="unit")
            )
            yield form_row("Unit width", FieldInput(last["width"], type="number", compact=True, id="width"), Label("s", classes="unit"))
            yield form_row("Delay", FieldInput(last["delay"], type="number", compact=True, id="delay"), Label("s", classes="unit"))
            yield Static("", id="error")
            yield Label("+ amplitude = trailing edge down: elevator nose down,\n"
                        "aileron roll left, rudder yaw left; adds to pilot and trim.", classes="hint")  # fmt: skip
            yield Label("ctrl+s injects (enter too, in a number), escape cancels", classes="hint")
            yield self.buttons("Inject")

    def action_ok(self) -> None:
        super().action_ok()
        if self.is_attached and self.app.screen is not self:  # injected: remember it for the next time
            _LAST_MANOEUVRE[self.app] = {f: field_text(self, f) for f in MANOEUVRE_FIELDS}

    def arguments(self) -> dict[str, Any]:
        control = field_text(self, "control")
        shape = field_text(self, "shape")
        amp = parse_number(field_text(self, "amplitude"), "amplitude")
        width = parse_number(field_text(self, "width"), "unit width")
        delay = parse_number(field_text(self, "delay"), "delay")
        lo, hi = self._limits.get(control, (-30.0, 30.0))
        if not (abs(amp) > 0.0 and lo <= amp <= hi and lo <= -amp <= hi):
            raise ValueError(f"amplitude must be non-zero and within the {control} travel, ±{min(-lo, hi):.1f} deg")
        if not 0.01 <= width <= 600.0:
            raise ValueError("unit width must be 0.01..600 s")
        if not 0.0 <= delay <= 3600.0:
            raise ValueError("delay must be 0..3600 s")
        return {"control": control, "shape": shape, "amplitude": math.radians(amp), "width_s": width, "delay_s": delay}
