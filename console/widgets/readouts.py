"""Numeric read-outs in FTE units: label, value, unit, one per line (plain text: cheap at 10 Hz)."""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from console.store import Store
from console.units import Q

OBSERVER_READOUTS = (
    "alt_msl_m", "cas_mps", "tas_mps", "gs_mps", "mach", "vs_mps", "theta_rad", "gamma_rad", "phi_rad",
    "psi_rad", "track_rad", "alpha_rad", "beta_rad", "nz_g", "elevator_rad", "aileron_rad", "rudder_rad",
    "throttle_cmd", "fuel_kg", "cg_x_mac",
)  # fmt: skip
VALUE_W, UNIT_W = 9, 6


class Readouts(Widget):
    DEFAULT_CSS = """
    Readouts { width: 30; height: 1fr; padding: 0 1; }
    """

    def __init__(self, store: Store, names: tuple[str, ...] = OBSERVER_READOUTS, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.names = names

    def render(self) -> Text:
        v = self.store.values
        width = max(1, self.size.width)
        label_w = max(3, width - VALUE_W - UNIT_W - 1)
        out = Text(no_wrap=True, overflow="crop")
        for i, name in enumerate(self.names[: max(1, self.size.height)]):
            q = Q[name]
            label = (q.short or q.label) if len(q.label) > label_w else q.label
            out.append(f"{label[:label_w]:<{label_w}}")
            out.append(f"{q.text(v.get(name)).strip():>{VALUE_W}}", "bold")
            out.append(f" {q.unit:<{UNIT_W}}"[: UNIT_W + 1], "dim")
            if i < len(self.names) - 1:
                out.append("\n")
        return out
