"""The status header: aircraft, link, time, run state, time scale, recording, pacing; active failures and alarms.

The first line is the flight at a glance and is cut at the terminal's edge; the failures and
alarms below it wrap onto as many lines as they need, so that a message (why the run stopped, what
an alarm says) is never cut: it is what the FTE must read in full."""

from __future__ import annotations

import time
from typing import Any

from rich.text import Text
from textual.widget import Widget

from console.store import Store
from console.values import Signals, finite, mapping, number


class StatusBar(Widget):
    DEFAULT_CSS = """
    StatusBar { height: auto; min-height: 2; background: $panel; color: $text; padding: 0 1; }
    """

    def __init__(self, store: Store, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.link = "connecting"
        self.link_ok = False
        self._laid_out: tuple[str, int] | None = None
        """The alarm text and width the header's height was laid out for."""

    def render(self) -> Text:
        head = self.header_line()
        head.truncate(max(1, self.size.width), overflow="ellipsis")
        alarms = self.alarm_lines()
        if (alarms.plain, self.size.width) != self._laid_out:  # another number of lines, maybe: lay out again
            self._laid_out = (alarms.plain, self.size.width)
            self.call_later(self.refresh, layout=True)
        t = Text(no_wrap=False, overflow="fold")
        t.append_text(head)
        t.append("\n")
        t.append_text(alarms)
        return t

    def header_line(self) -> Text:
        """Aircraft, link, time, run state, time scale, recording, pacing, source (cut at the edge)."""
        st = self.store
        f = st.latest or {}
        cat = st.catalogue
        narrow = self.size.width < 120
        profile = mapping(cat.get("profile"))
        name = (profile.get("name") if narrow else profile.get("title")) or mapping(cat.get("recording")).get("path") or "ftelab"
        t = Text()
        t.append(f"{name}", "bold")
        t.append("  ")
        t.append(f" {self.link} ", "bold black on green" if self.link_ok else "bold white on red")
        if f and self.link_ok:
            state = str(f.get("state", "?")).upper()
            style = {"RUNNING": "bold black on green", "FROZEN": "bold black on yellow", "STOPPED": "bold white on red"}.get(state, "bold")
            t.append(f"  t {number(f.get('t_s')):.1f} s  " if narrow else f"  t {number(f.get('t_s')):9.2f} s  ")
            t.append(f" {state} ", style)
            scale = f.get("time_scale", 1.0)
            if isinstance(scale, (int, float)):
                t.append(f"  x{scale:g}", "bold yellow" if scale != 1.0 else "")
            else:
                t.append("  x max", "bold yellow")
            if mapping(f.get("recording")).get("active"):
                t.append("  ")
                t.append(" REC ", "bold white on red")
            if narrow and st.role == "observer":
                t.append("  OBSERVER", "bold cyan")
            if narrow:  # at 80 columns the Observer's read-outs may end above the mass and CG: they are here
                t.append(f"  {loading_text(st.values)}", "bold")
            p = mapping(f.get("pacing"))
            overruns = number(p.get("overruns"))
            jitter = number(p.get("jitter_p99_ms"))
            pacing = f"  {overruns:.0f} ovr {jitter:.1f} ms" if narrow else f"  pacing {overruns:.0f} ovr, jitter {jitter:.1f} ms p99"
            t.append(pacing, "bold red" if overruns else "green")
            if not narrow:
                t.append(f"  {f.get('source', '')}", "dim")
            xp = mapping(f.get("link"))
            if xp:
                t.append(xplane_text(xp, narrow), "bold red" if xp.get("state") != "up" else "green")
            if not narrow and st.role == "observer":
                t.append("  OBSERVER (read-only)", "bold cyan")
            if not narrow:
                t.append(f"  {loading_text(st.values)}")
        return t

    def alarm_lines(self) -> Text:
        """The active failures and the alarms with their whole messages, wrapped (never cut)."""
        st = self.store
        f = st.latest or {}
        t = Text(no_wrap=False, overflow="fold")
        failed = (
            [str(x) for x in f.get("failures") or [] if isinstance(x, str)]
            if f and self.link_ok and isinstance(f.get("failures"), list)
            else []
        )
        if failed:
            t.append(f" FAIL {', '.join(failed)} ", "bold white on red")
            t.append(" ")
        if st.alarms:
            blink = int(time.monotonic() * 2) % 2 == 0
            for aid, al in st.alarms.items():
                flashing = aid in st.unacknowledged and blink
                style = "bold white on red" if flashing else ("red" if al.get("severity") == "critical" else "yellow")
                t.append(f" {aid}: {al.get('message', '')} ", style)
                t.append(" ")
            if st.unacknowledged:
                t.append("(a: acknowledge)", "dim")
        elif not failed:
            t.append("no alarms", "dim")
        return t


def xplane_text(xp: dict[str, Any], narrow: bool) -> str:
    """The X-Plane link in the header: version, state, reply rate, packet loss, last packet age."""
    ver = xp.get("version")
    state = str(xp.get("state", "?"))
    rate, loss, age = number(xp.get("rate_hz")), number(xp.get("loss_pct")), number(xp.get("last_packet_age_s"))
    if narrow:
        return f"  XP{ver or '?'} {state} {rate:.0f}Hz"
    last = f"last {age * 1000:.0f} ms" if age == age else "no packet yet"
    return f"  X-Plane {ver or '?'} {state} {rate:.0f} Hz, loss {loss:.1f} %, {last}"


def loading_text(values: Signals) -> str:
    """Mass and CG in the header: ``9290 kg 25.0%MAC`` (``----`` where the daemon sends none)."""
    mass, cg = finite(values.get("mass_kg")), finite(values.get("cg_x_mac"))
    ms = f"{mass:.0f} kg" if mass is not None else "---- kg"
    return f"{ms} {cg * 100:.1f}%MAC" if cg is not None else f"{ms} ----%MAC"
