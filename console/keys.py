"""Every key of the console, in one table: the footer, the help screen and the command palette are
all built from it, so a key cannot exist without being listed.

A key either works everywhere or only on some screens (``screens``): those keys are shown in the
footer, and do something, only while one of their screens is shown; they run the shown panel's
``action_<name>`` method (action ``panel('<name>')``)."""

from __future__ import annotations

from dataclasses import dataclass

from textual.actions import parse
from textual.binding import Binding


@dataclass(frozen=True)
class Key:
    key: str
    action: str
    label: str
    """Short text for the footer."""
    help: str
    """One line for the help screen and the command palette."""
    instructor: bool = False
    """Changes the flight: unavailable (greyed) to an observer and while the link is down."""
    footer: bool = True
    display: str | None = None
    screens: tuple[str, ...] = ()
    """Only on these screens (tab ids); empty: everywhere."""
    command: str | None = None
    """The daemon command the key sends: greyed when the daemon's source cannot run it (X-Plane
    cannot be frozen or reset from here)."""


TABS: tuple[tuple[str, str], ...] = (
    ("observer", "Observer"),
    ("instruments", "Instruments"),
    ("views", "Views"),
    ("loading", "Loading"),
    ("failures", "Failures"),
    ("environment", "Environment"),
    ("events", "Events"),
)
"""(id, title) of the screens, in the order of their number keys."""

FORMS = ("loading", "environment")

KEYS: tuple[Key, ...] = (
    *(Key(str(i + 1), f"show_tab('{tid}')", title, f"show the {title} screen", footer=False) for i, (tid, title) in enumerate(TABS)),
    Key("space", "toggle_freeze", "Freeze/Run", "freeze the simulation, or run it again", instructor=True, command="freeze"),
    Key(
        "full_stop",
        "step",
        "Step",
        "while frozen: advance 0.1 s of simulated time",
        instructor=True,
        footer=False,
        display=".",
        command="step",
    ),
    Key("s", "snapshot_save", "Snap", "save a snapshot of the whole state under a name", instructor=True, command="snapshot_save"),
    Key("S", "snapshot_recall", "Recall", "recall a saved snapshot", instructor=True, command="snapshot_recall"),
    Key("x", "reset", "Reset", "back to the scenario's initial condition (asks first)", instructor=True, command="reset"),
    Key("t", "trim", "Trim", "trim now at the current speed, altitude and heading", instructor=True, footer=False, command="trim"),
    Key("r", "toggle_record", "Rec", "start or stop recording to CSV", instructor=True),
    Key(
        "m",
        "manoeuvre",
        "Manoeuvre",
        "inject a step, doublet or 3-2-1-1 on elevator, aileron or rudder",
        instructor=True,
        command="manoeuvre",
    ),
    Key(
        "plus",
        "time_scale(1)",
        "Faster",
        "run faster (time scale up one step)",
        instructor=True,
        footer=False,
        display="+",
        command="time_scale",
    ),
    Key(
        "minus",
        "time_scale(-1)",
        "Slower",
        "run slower (time scale down one step)",
        instructor=True,
        footer=False,
        display="-",
        command="time_scale",
    ),
    Key(
        "equals_sign",
        "time_scale(0)",
        "Real time",
        "back to real time (x1)",
        instructor=True,
        footer=False,
        display="=",
        command="time_scale",
    ),
    Key("w", "cycle_window", "Window", "strip-chart time window: 30 s, 2 min, 10 min"),
    Key("c", "choose_channels", "Channels", "choose which channels the strip charts plot"),
    Key("a", "acknowledge", "Ack", "acknowledge the flashing alarms"),
    Key("escape", "leave_field", "Leave field", "leave a form field (then the screen keys work again)", footer=False, display="esc"),
    Key("question_mark", "help", "Help", "this list of keys", display="?"),
    Key("q", "quit", "Quit", "leave the console (the daemon keeps running)"),
    # --- keys of some screens only (shown first in the footer while their screen is shown) ---
    Key(
        "ctrl+s",
        "panel('apply')",
        "Apply",
        "apply the staged form: the loading, or the whole weather at once",
        instructor=True,
        screens=FORMS,
    ),
    Key("ctrl+r", "panel('revert')", "Revert", "refill the form with the daemon's current values (drops the staged edits)", screens=FORMS),
    Key("f", "panel('fail_now')", "Fail now", "fail the selected item now, in its first mode", instructor=True, screens=("failures",)),
    Key(
        "F",
        "panel('schedule')",
        "Schedule",
        "choose the mode, its parameters, a trigger and an end (also enter)",
        instructor=True,
        screens=("failures",),
    ),
    Key(
        "u", "panel('clear')", "Clear", "end the selected item's failure and disarm its armed ones", instructor=True, screens=("failures",)
    ),
    Key(
        "U",
        "panel('clear_all')",
        "Clear all",
        "end every failure and disarm every armed one (asks first)",
        instructor=True,
        screens=("failures",),
    ),
    Key(
        "ctrl+n",
        "panel('add_row')",
        "Add row",
        "add a wind layer (or a cloud layer, from the clouds) below the focused one",
        instructor=True,
        screens=("environment",),
    ),
    Key("ctrl+y", "panel('delete_row')", "Del row", "delete the focused wind or cloud layer", instructor=True, screens=("environment",)),
    Key("p", "panel('preset')", "Preset", "apply a named weather preset (bundled or your own)", instructor=True, screens=("environment",)),
    Key(
        "P",
        "panel('save_preset')",
        "Save preset",
        "save the daemon's weather now as your own preset",
        instructor=True,
        screens=("environment",),
    ),
    Key("g", "panel('gust')", "Gust", "a 1-cosine gust along a body axis", instructor=True, screens=("environment",)),
    Key("b", "panel('storm')", "Storm", "place or remove a microburst (downdraft and outflow)", instructor=True, screens=("environment",)),
)

TIME_SCALES: tuple[float, ...] = (0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0)


def _parsed(action: str) -> tuple[str, tuple[object, ...]]:
    _namespace, name, params = parse(action)
    return name, tuple(params)


KEY_BY_ACTION: dict[tuple[str, tuple[object, ...]], Key] = {_parsed(k.action): k for k in KEYS}
"""(action name, parameters) -> its key, as Textual's ``check_action`` is asked."""


def bindings() -> list[Binding]:
    """The screens' keys first: the footer shows them before the global ones (it truncates at 80 columns)."""
    ordered = [k for k in KEYS if k.screens] + [k for k in KEYS if not k.screens]
    return [Binding(k.key, k.action, k.label, show=k.footer, key_display=k.display) for k in ordered]


def shown(k: Key) -> str:
    return k.display or {"space": "space"}.get(k.key, k.key)


def screen_titles(k: Key) -> str:
    titles = dict(TABS)
    return ", ".join(titles[s] for s in k.screens)
