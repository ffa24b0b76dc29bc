"""The roads of the benchmark: ISO 8608 classes at three speeds, the square edge, a pothole, the washboard.

Every concept meets the same roads: a road's samples are made from the road, its speed, duration and
seed alone (its ``profile``, :data:`smoothride.roads.registry.RoadAtSpeed`), so two jobs that build it
get the same samples.
A random road is faded in over :data:`FADE_IN` (a half-cosine window), so that no run starts
with the step an ISO 8608 track has at t = 0 and the figures measure the road, not the start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smoothride.roads.events import BumpRoad, WashboardRoad
from smoothride.roads.inputs import SampledProfile
from smoothride.roads.iso8608 import ISO8608Road
from smoothride.roads.registry import RoadAtSpeed
from smoothride.units import INCH

#: the fade-in of a random road [s]
FADE_IN = 1.0
KM_H = 1.0 / 3.6
#: the thesis's 20 mph [m/s]
TWENTY_MPH = 20 * 0.44704
#: the thesis's washboard speed, 30 mph (18 rad/s over 15.4 ft) [m/s]
THIRTY_MPH = 30 * 0.44704


@dataclass(frozen=True)
class RoadCase:
    """One road at one speed, with the seeds it is averaged over.

    Attributes
    ----------
    name : str
        Its label in tables and JSON (``iso8608:C``, ``edge``, ``pothole``, ``washboard``).
    road : ISO8608Road, BumpRoad, WashboardRoad or ProfileRoad
        The road (:data:`smoothride.roads.registry.RoadAtSpeed`); its ``spec`` is its text in tables and JSON.
    speed : float
        Forward speed [m/s].
    duration : float
        Simulated time [s].
    seeds : tuple of int
        The seeds of a random road (one seed, 0, for a deterministic one).
    comfort : str
        The comfort measure its front and matched table rank by: ``comfort_weighted_rms`` (a_w) on
        random roads and the washboard, ``vibration_dose_value`` on the edge and pothole (ISO 2631-1
        asks for VDV where the crest factor of a shock exceeds 9).
    """

    name: str
    road: RoadAtSpeed
    speed: float
    duration: float
    seeds: tuple[int, ...] = (0,)
    comfort: str = "comfort_weighted_rms"

    @property
    def random(self) -> bool:
        """Whether the road is an ISO 8608 random road (averaged over its seeds)."""
        return isinstance(self.road, ISO8608Road)

    @property
    def key(self) -> str:
        """``name@speed`` [km/h], unique within a benchmark."""
        return f"{self.name}@{self.speed / KM_H:.0f}km/h"

    def profile(self, seed: int) -> SampledProfile:
        """The road met at :attr:`speed` for :attr:`duration` with ``seed`` (faded in when random).

        Parameters
        ----------
        seed : int
            One of :attr:`seeds`.

        Returns
        -------
        SampledProfile
            The profile in time.
        """
        road = self.road.profile(self.speed, self.duration, seed)
        if not self.random:
            return road
        window = 0.5 - 0.5 * np.cos(np.pi * np.clip(road.times / FADE_IN, 0.0, 1.0))
        return SampledProfile(road.times, road.heights * window)


def road_cases(classes=("A", "B", "C", "D", "E"), speeds_km_h=(30.0, 80.0, 130.0), seeds=(0, 1, 2, 3, 4),
               random_duration: float = 8.0, events: bool = True, washboard: bool = True) -> tuple[RoadCase, ...]:
    """The benchmark's roads: each ISO 8608 class at each speed over ``seeds``; the 1-inch square edge
    at 20 mph (a 1 in rise whose top outlasts the run, its corner enveloped over the thesis's
    0.015 s), a 1-inch, 0.3 m pothole at 20 mph, and the thesis's 1-inch, 15.4 ft washboard at 30 mph.

    Parameters
    ----------
    classes : sequence of str
        ISO 8608 classes.
    speeds_km_h : sequence of float
        Speeds of the random roads [km/h].
    seeds : sequence of int
        Seeds of every random road.
    random_duration : float
        Simulated time on a random road [s].
    events : bool
        Include the edge and the pothole.
    washboard : bool
        Include the washboard.

    Returns
    -------
    tuple of RoadCase
        The random roads, then the edge, pothole and washboard.
    """
    out = [RoadCase(f"iso8608:{c}", ISO8608Road(c), v * KM_H, random_duration, tuple(int(s) for s in seeds))
           for c in classes for v in speeds_km_h]
    if events:
        out.append(RoadCase("edge", BumpRoad(1.0 * INCH, 30.0), TWENTY_MPH, 1.5, comfort="vibration_dose_value"))
        out.append(RoadCase("pothole", BumpRoad(-1.0 * INCH, 0.3), TWENTY_MPH, 1.5, comfort="vibration_dose_value"))
    if washboard:
        out.append(RoadCase("washboard", WashboardRoad(1.0 * INCH), THIRTY_MPH, 5.0))
    return tuple(out)
