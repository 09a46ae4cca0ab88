"""The discrete 1-cosine gust of MIL-F-8785C §3.7.4 (the shape of the MathWorks Aerospace Blockset's
"Discrete Wind Gust Model", which implements 8785C).

The gust is a function of the distance flown into it (the caller integrates true airspeed from
the trigger), not of time: ``v(x) = (vm/2) (1 - cos(pi x/dm))`` for ``0 <= x <= dm``.

* ``"hold"`` is 8785C's shape: after ``dm`` the gust holds ``vm`` (it never ends by itself);
* ``"full"`` continues the same cosine back down over the next ``dm`` and ends at ``2 dm`` (the
  common up-and-down variant; 14 CFR 25.341(a) has this shape with ``H = dm``).

``axis`` is a body axis at the trigger (``"u"`` along x, forward; ``"v"`` along y, right; ``"w"``
along z, down); positive values are air moving along the positive axis, so a positive ``"w"`` gust
is a downdraft and a positive ``"u"`` gust a tailwind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from sim_core.environment.validate import finite_fields, one_of, within
from sim_core.errors import WeatherError

GustAxis = Literal["u", "v", "w"]
GustShape = Literal["full", "hold"]
AXES: tuple[GustAxis, ...] = ("u", "v", "w")
SHAPES: tuple[GustShape, ...] = ("full", "hold")
MAX_AMPLITUDE_MPS = 50.0
LENGTH_RANGE_M = (1.0, 2000.0)


@dataclass(frozen=True)
class CosineGust:
    """A 1-cosine gust of peak ``amplitude_mps`` (vm) building up over ``length_m`` (dm)."""

    amplitude_mps: float
    length_m: float
    axis: GustAxis
    shape: GustShape = "full"

    def __post_init__(self) -> None:
        finite_fields(self, ("amplitude_mps", "length_m"), "gust")
        if abs(self.amplitude_mps) > MAX_AMPLITUDE_MPS:
            raise WeatherError(f"gust: amplitude {self.amplitude_mps:g} m/s is beyond +/-{MAX_AMPLITUDE_MPS:g} m/s")
        within("gust", "length", self.length_m, LENGTH_RANGE_M, "m")
        one_of("gust", "axis", self.axis, AXES)
        one_of("gust", "shape", self.shape, SHAPES)

    def value(self, distance_m: float) -> float:
        """The gust velocity (m/s, along ``axis``) after flying ``distance_m`` into it."""
        x, dm = distance_m, self.length_m
        if x <= 0.0:
            return 0.0
        if self.shape == "hold":
            if x >= dm:
                return self.amplitude_mps
        elif x >= 2.0 * dm:
            return 0.0
        return 0.5 * self.amplitude_mps * (1.0 - math.cos(math.pi * x / dm))

    def done(self, distance_m: float) -> bool:
        """True once a ``"full"`` gust is over (``distance_m >= 2 dm``); a ``"hold"`` gust never is."""
        return self.shape == "full" and distance_m >= 2.0 * self.length_m
