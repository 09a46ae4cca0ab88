"""The console's drawings: instruments, aircraft views, CG envelope (pure functions and widgets)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rich.text import Text
from textual.app import App, ComposeResult

from console.braille import Canvas
from console.store import Store
from console.widgets.attitude import HORIZON, attitude_canvas, attitude_geometry, draw_attitude
from console.widgets.drawing import LADDER, SYMBOL
from console.widgets.envelope import CgEnvelope, Envelope, Preview, draw_envelope, envelope_canvas, inside_envelope
from console.widgets.heading import heading_canvas
from console.widgets.instruments import InstrumentPanel, draw_panel
from console.widgets.systems import systems_canvas
from console.widgets.tapes import asi_canvas, vsi_canvas, vsi_scale_fpm
from console.widgets.turn import BALL_FULL_DEG, ball_offset, turn_canvas, turn_rate_dps
from console.widgets.views import AIR, BODY, GROUND_VEC, AircraftViews, draw_views, side_view, top_view

G0 = 9.80665  # standard gravity, m/s^2
KT_MPS = 1852.0 / 3600.0

CATALOGUE = {
    "engines": [{"name": "left", "position_m": [1.4, -1.8, 0.0]}, {"name": "right", "position_m": [1.4, 1.8, 0.0]}],
    "surfaces": {
        "elevator": {"min_rad": -0.35, "max_rad": 0.35, "rate_radps": 1.0},
        "aileron": {"min_rad": -0.3, "max_rad": 0.3, "rate_radps": 1.0},
        "rudder": {"min_rad": -0.4, "max_rad": 0.4, "rate_radps": 1.0},
        "flap": {"min_rad": 0.0, "max_rad": 0.7, "rate_radps": 0.1},
    },
    "limits": {
        "max_mass_kg": 2200.0, "vne_mps": 100.0, "mmo": None, "stall_alpha_rad": 0.26,
        "cg_envelope": {"mass_kg": [1500.0, 2200.0], "forward_mac": [0.20, 0.25], "aft_mac": [0.36, 0.36]},
    },
    "geometry": {"wing_area_m2": 16.0, "span_m": 11.0, "mac_m": 1.5, "mac_le_x_m": 0.0},
    "stations": [], "tanks": [],
}  # fmt: skip


def level_values(**over: float) -> dict[str, float]:
    """A light twin in level cruise (hand-built, SI)."""
    v = {
        "alt_msl_m": 2438.4, "alt_agl_m": 2438.4, "cas_mps": 85.0, "tas_mps": 95.0, "gs_mps": 95.0, "mach": 0.29, "vs_mps": 0.0,
        "phi_rad": 0.0, "theta_rad": 0.0, "psi_rad": 0.0, "track_rad": 0.0, "gamma_rad": 0.0, "alpha_rad": 0.0, "beta_rad": 0.0,
        "p_radps": 0.0, "q_radps": 0.0, "r_radps": 0.0, "nz_g": 1.0, "ny_g": 0.0, "elevator_rad": 0.03, "aileron_rad": 0.0,
        "rudder_rad": 0.0, "flap_rad": 0.0, "elevator_trim_rad": 0.03, "aileron_trim_rad": 0.0, "rudder_trim_rad": 0.0,
        "throttle_cmd": 0.8, "throttle_1": 0.8, "throttle_2": 0.8, "thrust_1_n": 1000.0, "thrust_2_n": 1000.0,
        "mass_kg": 2000.0, "cg_x_mac": 0.30, "fuel_kg": 290.0, "wind_n_mps": 0.0, "wind_e_mps": 0.0, "wind_d_mps": 0.0,
    }  # fmt: skip
    v.update(over)
    return v


def assert_fits(text: Text, width: int, height: int) -> None:
    lines = text.plain.split("\n")
    assert len(lines) == height
    assert all(Text(line).cell_len == width for line in lines), [Text(line).cell_len for line in lines]


def style_at(text: Text, index: int) -> str:
    """The combined style (as a string) of one character of a rendered Text."""
    return " ".join(str(s.style) for s in text.spans if s.start <= index < s.end)


def fit_line(dots: list[tuple[int, int]]) -> tuple[float, float]:
    """Least-squares slope and intercept of y_up = a x + b through dots given in screen (y down) axes."""
    x = np.array([d[0] for d in dots], dtype=float)
    y = -np.array([d[1] for d in dots], dtype=float)
    a, b = np.polyfit(x, y, 1)
    return float(a), float(b)


# --- braille canvas ----------------------------------------------------------------------------
def test_braille_dots_follow_the_unicode_numbering() -> None:
    """Oracle: Unicode braille patterns (U+2800 + bits, dots 1-8): the top row of a cell is dots 1
    and 4 (bits 0x01, 0x08), so a line along the top of two cells is U+2809 twice; the left column
    is dots 1, 2, 3, 7 (U+2847)."""
    c = Canvas(3, 2)
    c.line(0, 0, 3, 0)
    c.line(4, 4, 4, 7)
    assert c.render().plain == "⠉⠉ \n  ⡇"
    assert sorted(c.lit_dots()) == sorted([(0, 0), (1, 0), (2, 0), (3, 0), (4, 4), (4, 5), (4, 6), (4, 7)])


def test_braille_fill_clip_and_stamp() -> None:
    """Oracle: geometry: a filled 4 x 8 dot rectangle is two full cells; a segment running far off
    the canvas is clipped, not walked; a stamped sprite adds its dots and labels over a canvas."""
    c = Canvas(4, 3)
    c.fill_polygon([(0, 0), (3, 0), (3, 7), (0, 7)], "red")
    assert c.render().plain.split("\n")[:2] == ["⣿⣿  ", "⣿⣿  "]
    c.line(-1e9, 10, 1e9, 10)  # would be 2e9 steps without clipping
    c.line(float("nan"), 0, 1, 1)
    assert c.render().plain.split("\n")[2] == "⠤⠤⠤⠤"
    s = Canvas(4, 3)
    s.text(3, 0, "x", "bold")
    s.dot(7, 11, "blue")
    c.stamp(s.sprite())
    assert c.render().plain.split("\n")[0] == "⣿⣿ x" and c.render().plain.split("\n")[2] == "⠤⠤⠤⢤"


# --- attitude ---------------------------------------------------------------------------------
def test_horizon_at_30_deg_right_bank_rises_to_the_right() -> None:
    """Oracle: the artificial horizon of a right-wing-down bank phi is the line through the
    aircraft symbol turned by phi (counter-clockwise on the face: it rises on the right), slope tan(phi);
    braille dots are square so the slope holds in dot units.  Tolerance: about one cell."""
    w, h = 60, 30
    c = attitude_canvas({"phi_rad": math.radians(30.0), "theta_rad": 0.0}, w, h)
    dots = c.lit_dots(HORIZON)
    assert len(dots) > 40
    slope, _ = fit_line(dots)
    assert slope == pytest.approx(math.tan(math.radians(30.0)), abs=0.03)
    cx, cy, _, _ = attitude_geometry(w, h)
    for x, y in dots:  # every horizon dot within a cell of the ideal line through the centre
        dist = abs((-(y - cy)) - math.tan(math.radians(30.0)) * (x - cx)) * math.cos(math.radians(30.0))
        assert dist <= 2.5


def test_left_bank_mirrors_right_bank() -> None:
    """Oracle: symmetry: phi = -30 deg (left wing down) gives slope -tan(30 deg)."""
    c = attitude_canvas({"phi_rad": math.radians(-30.0), "theta_rad": 0.0}, 60, 30)
    slope, _ = fit_line(c.lit_dots(HORIZON))
    assert slope == pytest.approx(-math.tan(math.radians(30.0)), abs=0.03)


def _rows_with_dots(c: Canvas, style: str, x_lo: float, x_hi: float) -> dict[int, int]:
    counts: dict[int, int] = {}
    for x, y in c.lit_dots(style):
        if x_lo <= x <= x_hi:
            counts[y] = counts.get(y, 0) + 1
    return counts


def test_pitch_up_10_deg_moves_the_horizon_down_by_the_ladder_spacing() -> None:
    """Oracle: pitch ladder definition: at theta = 0 the 10 deg rung is one ladder spacing above
    the horizon; nose up 10 deg brings the horizon down by exactly that spacing (within a dot), so
    the 10 deg rung now sits on the aircraft symbol."""
    w, h = 80, 40
    cx, cy, _, _ = attitude_geometry(w, h)
    level = attitude_canvas({"phi_rad": 0.0, "theta_rad": 0.0}, w, h)
    up = attitude_canvas({"phi_rad": 0.0, "theta_rad": math.radians(10.0)}, w, h)
    y_h0 = float(np.mean([y for _, y in level.lit_dots(HORIZON)]))
    y_h10 = float(np.mean([y for _, y in up.lit_dots(HORIZON)]))
    # the rungs in the level picture: rows above the horizon with many ladder dots near the centre line
    rows = _rows_with_dots(level, LADDER, cx - 30, cx + 30)
    rungs = sorted((y for y, n in rows.items() if n >= 8 and y < y_h0), reverse=True)
    longest = max(rows[y] for y in rungs)
    ten = next(y for y in rungs if rows[y] >= 0.9 * longest)  # the first long rung above the horizon
    spacing = y_h0 - ten
    assert spacing > 8
    assert y_h10 - y_h0 == pytest.approx(spacing, abs=1.0)
    assert y_h0 == pytest.approx(cy, abs=1.0)


def test_bank_pointer_moves_to_the_left_30_deg_mark_in_a_right_bank() -> None:
    """Oracle: a sky pointer turns with the horizon (counter-clockwise for phi > 0), so at 30 deg
    right bank it sits at the bank-scale angle 30 deg left of the top."""
    w, h = 80, 40
    cx, cy, _, radius = attitude_geometry(w, h)
    c = attitude_canvas({"phi_rad": math.radians(30.0), "theta_rad": math.radians(20.0)}, w, h)
    near_scale = [(x, y) for x, y in c.lit_dots(SYMBOL) if math.hypot(x - cx, y - cy) > 0.7 * radius]
    assert near_scale
    ang = math.degrees(math.atan2(-np.mean([x - cx for x, _ in near_scale]), -np.mean([y - cy for _, y in near_scale])))
    assert ang == pytest.approx(30.0, abs=4.0)


def test_attitude_readout_and_missing_values() -> None:
    """Oracle: the units table (rad -> deg); absent or NaN attitude draws no horizon and reads '----'."""
    t = draw_attitude({"phi_rad": math.radians(30.0), "theta_rad": math.radians(10.0)}, 34, 11)
    assert "10.00°" in t.plain and "30.0°" in t.plain
    for vals in ({}, {"phi_rad": math.nan, "theta_rad": math.nan}):
        c = attitude_canvas(vals, 34, 11)
        assert not c.lit_dots(HORIZON)
        assert "----" in c.render().plain


# --- heading, turn, slip ------------------------------------------------------------------------
@pytest.mark.parametrize(("w", "h"), [(24, 7), (59, 16)])
def test_heading_readout_at_west(w: int, h: int) -> None:
    """Oracle: heading psi = 3 pi / 2 rad is 270 deg (west), on the tape and on the rose."""
    t = heading_canvas(level_values(psi_rad=1.5 * math.pi, track_rad=1.5 * math.pi), w, h).render()
    assert "270" in t.plain


def test_heading_just_below_north_reads_000() -> None:
    """Oracle: compass cards read 000 (not 360) for headings rounding to north."""
    t = heading_canvas(level_values(psi_rad=2 * math.pi - 1e-4), 24, 7).render()
    assert "000" in t.plain and "360" not in t.plain


def test_turn_rate_of_a_standard_rate_level_turn() -> None:
    """Oracle: a level coordinated turn at rate psi-dot has body rates q = psi-dot sin(phi) cos(theta),
    r = psi-dot cos(phi) cos(theta) (Euler kinematics, Etkin); with tan(phi) = V psi-dot / g the
    coordinator must read back 3 deg/s."""
    rate = math.radians(3.0)
    v = 60.0
    phi = math.atan(v * rate / G0)
    theta = math.radians(2.0)
    vals = {
        "phi_rad": phi,
        "theta_rad": theta,
        "q_radps": rate * math.sin(phi) * math.cos(theta),
        "r_radps": rate * math.cos(phi) * math.cos(theta),
    }
    assert turn_rate_dps(vals) == pytest.approx(3.0, rel=1e-9)
    assert "+3.00°/s" in turn_canvas(vals, 24, 7).render().plain
    assert turn_rate_dps({"phi_rad": 0.0}) is None


def test_slip_ball_goes_opposite_to_the_side_force() -> None:
    """Oracle: the ball feels gravity and the tube only, so it settles along the apparent gravity,
    minus the specific force: positive ny (force to the right) puts it left; its angle is atan(ny/nz)."""
    assert ball_offset({"ny_g": 0.0, "nz_g": 1.0}) == 0.0
    assert ball_offset({"ny_g": 0.05, "nz_g": 1.0}) == pytest.approx(-math.degrees(math.atan(0.05)) / BALL_FULL_DEG)
    assert ball_offset({"ny_g": -0.05, "nz_g": 1.0}) > 0
    w, h = 40, 12
    for ny, side in ((0.1, -1), (-0.1, 1)):
        c = turn_canvas({"ny_g": ny, "nz_g": 1.0}, w, h)
        xs = [x for x, _ in c.lit_dots("bold white")]
        assert xs and side * (np.mean(xs) - c.dots_x / 2) > 3


# --- tapes, strip ------------------------------------------------------------------------------
def test_airspeed_tape_marks_vne_in_red_only_when_known() -> None:
    """Oracle: the catalogue's Vne (100 m/s = 194.4 kt): near it the tape shows a red band;
    without limits there is none."""
    near = asi_canvas(level_values(cas_mps=95.0), CATALOGUE, 9, 12).render()
    assert "Vne 194" in near.plain
    assert any("red" in str(s.style) for s in near.spans)
    none = asi_canvas(level_values(cas_mps=95.0), {}, 9, 12).render()
    assert not any("red" in str(s.style) for s in none.spans)
    assert "184.7" in near.plain  # 95 m/s in kt on the centre box


def test_engine_strip_and_trim_directions() -> None:
    """Oracle: per-engine throttle and thrust (0.8 -> 80 %, 1000 N -> 1.00 kN); conventions:
    aileron trim + rolls left, so its pointer sits left of the zero mark; elevator trim + is
    trailing edge down, nose down, towards ND on the right."""
    vals = level_values(aileron_trim_rad=0.1, elevator_trim_rad=0.1)
    lines = systems_canvas(vals, CATALOGUE, 22, 19).render().plain.split("\n")
    eng = [line for line in lines if line.startswith(("1 ▕", "2 ▕"))]
    assert len(eng) == 2 and all("80%" in line and "1.00" in line for line in eng)
    ai = next(line for line in lines if line.startswith("AI"))
    el = next(line for line in lines if line.startswith("EL"))
    assert ai.index("●") < ai.index("┼")
    assert el.index("●") > el.index("┼")


def test_vsi_reads_fpm_and_auto_ranges() -> None:
    """Oracle: 5.08 m/s = 1000 fpm (1 ft = 0.3048 m); 3000 fpm is off a +-2000 scale, so it widens."""
    t = vsi_canvas({"vs_mps": 5.08}, 10, 7).render()
    assert "+1000" in t.plain and "+2k" in t.plain
    assert vsi_scale_fpm(3000.0) == 4000.0


# --- sizes and missing data ---------------------------------------------------------------------
@pytest.mark.parametrize(("w", "h"), [(78, 19), (158, 43), (40, 10), (1, 1), (5, 3), (200, 60)])
def test_everything_fits_its_size(w: int, h: int) -> None:
    """Oracle: the widget contract: exactly h lines of w cells, whatever the size."""
    for vals, cat in ((level_values(phi_rad=0.5, theta_rad=0.2), CATALOGUE), ({}, {})):
        assert_fits(draw_panel(vals, cat, w, h), w, h)
        assert_fits(draw_views(vals, cat, w, h), w, h)
        assert_fits(draw_envelope(vals, cat, w, h, Preview(1800.0, 0.3, True)), w, h)


@pytest.mark.parametrize("bad", [{}, "nan"])
def test_missing_or_nan_values_draw_dashes(bad: object) -> None:
    """Oracle: the console rule: a missing or NaN value draws nothing and reads '----'."""
    vals = {} if bad == {} else {k: math.nan for k in level_values()}
    for w, h in ((78, 19), (158, 43)):
        panel = draw_panel(vals, CATALOGUE, w, h).plain
        assert "----" in panel
        assert "----" in draw_views(vals, CATALOGUE, w, h).plain
        assert "----" in draw_envelope(vals, CATALOGUE, w, h).plain


@pytest.mark.parametrize(
    "cat",
    [
        {"engines": "x", "surfaces": [1], "limits": "s", "geometry": None},
        {"limits": {"cg_envelope": {"mass_kg": [1.0, None], "forward_mac": [0.2], "aft_mac": None}}},
    ],
)
def test_garbage_catalogue_and_extreme_values_do_not_raise(cat: dict) -> None:
    """Oracle: the console rule: bad input draws what it can and never raises (angles of 1e9 rad,
    infinities, strings, wrong catalogue types)."""
    vals = level_values(alpha_rad=-1e9, phi_rad=100.0, cas_mps=1e9, vs_mps=-1e9, mass_kg=1e9)
    vals.update({"psi_rad": "x", "track_rad": math.inf, "gamma_rad": -math.inf})  # type: ignore[dict-item]
    for w, h in ((78, 19), (29, 25)):
        assert_fits(draw_panel(vals, cat, w, h), w, h)
        assert_fits(draw_views(vals, cat, w, h), w, h)
        assert_fits(draw_envelope(vals, cat, w, h, Preview(math.nan, 0.3, False)), w, h)


# --- aircraft views -----------------------------------------------------------------------------
def _principal_angle(dots: list[tuple[int, int]]) -> float:
    """The direction (deg, counter-clockwise, y up) of the dots' principal axis, in 0..180."""
    pts = np.array([(x, -y) for x, y in dots], dtype=float)
    pts -= pts.mean(axis=0)
    _, vecs = np.linalg.eigh(pts.T @ pts)
    vx, vy = vecs[:, -1]
    return math.degrees(math.atan2(vy, vx)) % 180.0


def test_side_view_turns_by_theta_with_true_angles() -> None:
    """Oracle: braille dots are square (2 x 4 in a 1 x 2 cell), so the silhouette's long axis
    turns on screen by the pitch angle itself: 45 deg nose up looks like 45 deg."""
    a0 = _principal_angle(side_view({"theta_rad": 0.0}, CATALOGUE, 50, 30).lit_dots(BODY))
    a45 = _principal_angle(side_view({"theta_rad": math.radians(45.0)}, CATALOGUE, 50, 30).lit_dots(BODY))
    assert (a45 - a0) % 180.0 == pytest.approx(45.0, abs=3.0)


def test_side_view_velocity_vector_climbs_with_gamma() -> None:
    """Oracle: gamma + = climbing: the flight-path vector points up and to the right (nose right)."""
    c = side_view({"theta_rad": 0.1, "gamma_rad": math.radians(20.0), "alpha_rad": 0.05}, CATALOGUE, 50, 30)
    dots = c.lit_dots(GROUND_VEC)
    cx = c.dots_x / 2
    far = [(x, y) for x, y in dots if x > cx + 20]
    assert far
    slope, _ = fit_line(far)
    assert math.degrees(math.atan(slope)) == pytest.approx(20.0, abs=4.0)


def test_top_view_track_and_sideslip_vectors() -> None:
    """Oracle: north up, bearings clockwise: a track of 090 points right (east); beta + puts the
    air-relative velocity to the right of the nose (heading 000 -> slightly east of north)."""
    c = top_view(level_values(track_rad=math.pi / 2, psi_rad=0.0, beta_rad=0.3), CATALOGUE, 50, 30)
    cx = c.dots_x / 2
    trk = c.lit_dots(GROUND_VEC)
    assert np.mean([x for x, _ in trk]) > cx + 10
    air = [(x, y) for x, y in c.lit_dots(AIR)]
    assert air and np.mean([x for x, _ in air]) > cx
    assert "trk 090°" in c.render().plain


def test_top_view_wind_from() -> None:
    """Oracle: air moving toward the south-east (wind_n -5, wind_e +5 m/s) blows from 315 deg at 13.7 kt."""
    t = top_view(level_values(wind_n_mps=-5.0, wind_e_mps=5.0), CATALOGUE, 50, 30).render().plain
    assert f"wind 315°/{math.hypot(5, 5) / KT_MPS:.0f}kt" in t


# --- CG envelope --------------------------------------------------------------------------------
def test_inside_envelope_by_interpolation() -> None:
    """Oracle: hand interpolation: forward limit 20 % MAC at 1500 kg, 25 % at 2200 kg -> 22.5 % at
    1850 kg; aft 36 %; masses outside 1500..2200 kg are outside; None is unbounded."""
    env = Envelope((1500.0, 2200.0), (0.20, 0.25), (0.36, 0.36))
    assert inside_envelope(env, 1850.0, 0.23) is True
    assert inside_envelope(env, 1850.0, 0.22) is False
    assert inside_envelope(env, 1850.0, 0.37) is False
    assert inside_envelope(env, 2300.0, 0.30) is False
    open_fwd = Envelope((1500.0, 2200.0), (None, None), (0.36, 0.36))
    assert inside_envelope(open_fwd, 1800.0, -1.0) is True
    assert inside_envelope(None, 1800.0, 0.3) is None


@pytest.mark.parametrize(("ok", "colour"), [(True, "green"), (False, "red")])
def test_envelope_preview_mark(ok: bool, colour: str) -> None:
    """Oracle: the widget contract: the preview point is green when ok, red when not, placed at
    its CG (x) and mass (y): a point at 30 % MAC lies between the 20 % and 36 % boundaries."""
    t = draw_envelope(level_values(), CATALOGUE, 78, 19, Preview(1800.0, 0.30, ok))
    plain = t.plain
    lines = plain.split("\n")
    row = next(i for i, line in enumerate(lines[1:-3], start=1) if "●" in line)
    i = plain.index("●", sum(len(line) + 1 for line in lines[:row]))
    assert colour in style_at(t, i)
    assert ("OK" if ok else "NOT OK") in plain
    col = lines[row].index("●")
    c = envelope_canvas(level_values(), CATALOGUE, 78, 19)
    edges = sorted({x // 2 for x, y in c.lit_dots("bold white") if y // 4 == row})
    assert edges and edges[0] < col < edges[-1]


def test_no_envelope_is_said() -> None:
    """Oracle: the widget contract: a profile without an envelope says so."""
    assert "no CG envelope" in draw_envelope(level_values(), {}, 60, 12).plain


def test_unbounded_aft_limit_runs_to_the_plot_edge() -> None:
    """Oracle: design of the catalogue: a None limit is unbounded; its boundary is drawn at the edge."""
    cat = {"limits": {"cg_envelope": {"mass_kg": [1000.0, 2000.0], "forward_mac": [0.2, 0.2], "aft_mac": [None, None]}}}
    c = envelope_canvas({"mass_kg": 1500.0, "cg_x_mac": 0.3}, cat, 60, 16)
    assert max(x for x, _ in c.lit_dots("bold white")) >= c.dots_x - 3


# --- widgets in an app --------------------------------------------------------------------------
def _store(values: dict[str, float], catalogue: dict) -> Store:
    store = Store()
    store.set_catalogue(catalogue, "instructor")
    store.add_frame({"t_s": 0.0, "signals": values})
    return store


class _Host(App[None]):
    def __init__(self, widget_cls: type, store: Store) -> None:
        super().__init__()
        self.widget_cls = widget_cls
        self.store = store

    def compose(self) -> ComposeResult:
        yield self.widget_cls(self.store, id="w")


@pytest.mark.parametrize("widget_cls", [InstrumentPanel, AircraftViews, CgEnvelope])
@pytest.mark.parametrize("size", [(80, 24), (160, 48)])
async def test_widgets_mount_and_render(widget_cls: type, size: tuple[int, int]) -> None:
    """Oracle: Textual's own compositor: each widget mounts with a Store, renders lines of its
    size, repaints on a new frame (and the envelope on a preview) without errors."""
    store = _store(level_values(phi_rad=0.5, theta_rad=0.1), CATALOGUE)
    app = _Host(widget_cls, store)
    async with app.run_test(size=size) as pilot:
        await pilot.pause()
        w = app.query_one("#w")
        assert w.size.width == size[0] and w.size.height == size[1]
        lines = [w.render_line(y) for y in range(w.size.height)]
        assert all(line.cell_length == size[0] for line in lines)
        assert any(line.text.strip() for line in lines)
        store.add_frame({"t_s": 1.0, "signals": level_values(psi_rad=1.5 * math.pi)})
        w.update_view()
        if isinstance(w, CgEnvelope):
            w.set_preview(1800.0, 0.3, False)
        await pilot.pause()
        text = "".join(w.render_line(y).text for y in range(w.size.height))
        if isinstance(w, InstrumentPanel):
            assert "270" in text
        if isinstance(w, CgEnvelope):
            assert "NOT OK" in text


def test_instruments_show_the_indicated_values() -> None:
    """Oracle: docs/signals.md: the flight instruments draw the *_ind_* signals (what the cockpit
    shows), so a blocked pitot moves the airspeed tape while the true CAS does not; a stream
    without indicated signals falls back to the true ones."""
    from console.widgets.instruments import cockpit_values

    v = {"cas_mps": 100.0, "ias_ind_mps": 120.0, "alt_msl_m": 1000.0, "alt_ind_m": 900.0, "phi_rad": 0.1}
    c = cockpit_values(v)
    assert c["cas_mps"] == 120.0 and c["alt_msl_m"] == 900.0 and c["phi_rad"] == 0.1
    assert v["cas_mps"] == 100.0  # the store's values are untouched
    old = {"cas_mps": 100.0}
    assert cockpit_values(old) is old
    xp = {"psi_rad": 1.0, "psi_ind_rad": float("nan")}  # a source that gives no indicated heading
    assert cockpit_values(xp)["psi_rad"] == 1.0
