"""The console's texts on inputs a review found them wrong for: a throttle manoeuvre (not an angle),
a random failure without a seed, an event without a usable wall-clock time, a per-engine channel
exported in the units the chart shows.  Oracles: the values worked out by hand."""

from __future__ import annotations

import csv
import io
import math

import numpy as np

from console.export import charts_csv
from console.panels.events import event_cells
from console.panels.failure_texts import trigger_text
from console.widgets.chart_marks import mark_for


def test_a_throttle_manoeuvre_is_marked_as_a_fraction_and_a_rudder_one_in_degrees() -> None:
    def manoeuvre(control: str, amplitude: float) -> str:
        event = {
            "t_s": 10.0,
            "kind": "command",
            "data": {"command": "manoeuvre", "args": {"control": control, "shape": "step", "amplitude": amplitude}},
        }
        mark = mark_for(event)
        assert mark is not None and mark.type == "M"
        return mark.text

    assert manoeuvre("throttle", 0.2) == "throttle step +0.20"
    assert manoeuvre("rudder", math.radians(2.0)) == "rudder step +2.0 deg"


def test_a_random_failure_without_a_seed_names_none() -> None:
    assert trigger_text({"mtbf_s": 900.0}) == "random, MTBF 900 s"
    assert trigger_text({"mtbf_s": 900.0, "seed": 7}) == "random, MTBF 900 s, seed 7"


def test_an_event_without_a_usable_wall_clock_time_shows_none() -> None:
    for wall in (math.nan, 1e300, -1e300):
        sim, clock, kind, message = event_cells({"t_s": 3.0, "wall_s": wall, "kind": "note", "message": "x"})
        assert (sim, clock, kind, message) == ("t = 3.0 s", "", "note", "x")
    assert event_cells({"t_s": math.inf, "kind": "note"})[0] == ""


def test_a_per_engine_channel_is_exported_in_the_chart_s_units() -> None:
    t = np.array([0.0, 0.1])
    cols = {"throttle_1": np.array([0.5, 0.8]), "thrust_2_n": np.array([4448.2216152605, 0.0])}
    rows = list(csv.reader(io.StringIO(charts_csv(t, cols, ["throttle_1", "thrust_2_n"]))))
    assert rows[0][1].endswith("(%)") and rows[0][2].endswith("(lbf)")
    assert float(rows[1][1]) == 50.0 and float(rows[2][1]) == 80.0
    assert abs(float(rows[1][2]) - 1000.0) < 1e-3  # 4448.22 N = 1000 lbf


def test_a_failure_kept_over_a_reset_is_not_marked_as_fired() -> None:
    """The daemon's event for a failure a reset kept active (docs/protocol.md): nothing fired then."""
    failure = {"id": "engine.1", "mode": "flameout"}
    kept = {
        "t_s": 0.0,
        "kind": "failure",
        "message": "engine.1 flameout kept over the reset",
        "data": {"what": "failure_active", "why": "kept", "failure": failure},
    }
    fired = {"t_s": 5.0, "kind": "failure", "message": "engine.1 flameout", "data": {"what": "failure_active", "failure": failure}}
    assert mark_for(kept) is None
    mark = mark_for(fired)
    assert mark is not None and mark.text == "engine.1 fired"


def test_the_export_writes_fixed_decimals_not_exponents() -> None:
    """A trimmed aileron at -4.4e-29 rad reads as the screen would, a little finer: -0.0000 deg."""
    text = charts_csv(
        np.array([0.0]), {"aileron_rad": np.array([-7.66e-31]), "alt_msl_m": np.array([4572.0])}, ["aileron_rad", "alt_msl_m"]
    )
    assert text.splitlines()[1] == "0.00,-0.0000,15000.00"
