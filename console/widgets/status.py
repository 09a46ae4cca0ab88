"""The status header: aircraft, link, time, run state, time scale, recording, pacing; active failures and alarms."""

from __future__ import annotations

import time
from typing import Any

from rich.text import Text
from textual.widget import Widget

from console.store import Store
from console.values import mapping, number


class StatusBar(Widget):
    DEFAULT_CSS = """
    StatusBar { height: 2; background: $panel; color: $text; padding: 0 1; }
    """

    def __init__(self, store: Store, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.link = "connecting"
        self.link_ok = False

    def render(self) -> Text:
        st = self.store
        f = st.latest or {}
        cat = st.catalogue
        narrow = self.size.width < 120
        profile = mapping(cat.get("profile"))
        name = (profile.get("name") if narrow else profile.get("title")) or mapping(cat.get("recording")).get("path") or "ftelab"
        t = Text(no_wrap=True, overflow="ellipsis")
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
            if st.role == "observer":
                t.append("  OBSERVER" if narrow else "  OBSERVER (read-only)", "bold cyan")
        t.append("\n")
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
