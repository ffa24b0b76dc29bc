"""Measured data printed in the thesis, transcribed as printed (inch-pound-second units).

Source: F. H. Speckhart, 1966, Chapter III: Table 1 (ramp input, 24 holes), Table 2 (ramp
input, 18 holes), Table 3 (oil viscosities at 80 F), Table 4 (release from a displaced
position); Appendix B: Table 5 (the ride-comfort survey).  Pairs of runs did not always
share the ramp height (e.g. 0.6 and 0.69 in): each row keeps its own (docs/thesis-notes.md,
'Tables 1-2 ramp heights').
"""

from __future__ import annotations

from typing import NamedTuple


class RampRow(NamedTuple):
    """One run of Tables 1-2: ramp height [in], shock type, oil, measured results.

    Parameters
    ----------
    table : int
        1 (24 holes) or 2 (18 holes).
    height_in : float
        Ramp height [in].
    inertial : bool
        True for the inertial-valve shock, False for the conventional one.
    oil : str
        The oil, a key of :data:`VISCOSITY_REYN`.
    overshoot_percent : float
        First overshoot [%].
    max_acceleration, min_acceleration : float
        Measured extreme body accelerations [in/s^2].
    max_jerk, min_jerk : float
        Measured extreme body jerks [in/s^3].
    """

    table: int
    height_in: float
    inertial: bool
    oil: str
    overshoot_percent: float
    max_acceleration: float  # [in/s^2]
    min_acceleration: float  # [in/s^2]
    max_jerk: float  # [in/s^3]
    min_jerk: float  # [in/s^3]

    @property
    def holes(self) -> int:
        """Number of orifice holes of the piston: 24 in Table 1, 18 in Table 2."""
        return 24 if self.table == 1 else 18


_C, _I = False, True

#: Table 1 (24 holes) and Table 2 (18 holes), rows in the printed order
RAMP_TESTS = (
    RampRow(1, 0.6, _C, "10W", 71, 131, -74, 3160, -2680),
    RampRow(1, 0.69, _I, "10W", 63, 116, -78, 2050, -2500),
    RampRow(1, 1.21, _C, "10W", 80, 163, -100, 3170, -3410),
    RampRow(1, 1.21, _I, "10W", 72, 156, -106, 2320, -3050),
    RampRow(1, 0.95, _C, "20W", 49, 159, -123, 3720, -3310),
    RampRow(1, 0.65, _I, "20W", 40, 111, -97, 2880, -2750),
    RampRow(1, 1.0, _C, "30", 53, 197, -165, 4400, -3900),
    RampRow(1, 1.0, _I, "30", 36, 145, -138, 3450, -3950),
    RampRow(1, 1.21, _C, "30", 53, 181, -179, 4300, -4800),
    RampRow(1, 1.21, _I, "30", 31, 144, -139, 3450, -3880),
    RampRow(1, 0.58, _C, "40", 51, 205, -133, 4350, -3220),
    RampRow(1, 0.56, _I, "40", 31, 132, -115, 3720, -3050),
    RampRow(1, 0.99, _C, "40", 56, 205, -190, 4200, -4400),
    RampRow(1, 1.03, _I, "40", 30, 162, -172, 2850, -4200),
    RampRow(1, 1.44, _C, "40", 59, 209, -208, 4390, -6420),
    RampRow(1, 1.43, _I, "40", 30, 156, -174, 3350, -5500),
    RampRow(2, 1.14, _C, "hydraulic", 50, 157, -106, 3160, -3410),
    RampRow(2, 1.07, _I, "hydraulic", 42, 143, -99, 1860, -3320),
    RampRow(2, 1.0, _C, "10W", 53, 173, -122, 3350, -3600),
    RampRow(2, 1.0, _I, "10W", 27, 146, -91, 2300, -3580),
)

#: Table 3: absolute viscosity at 80 F [reyn = lb s/in^2]
VISCOSITY_REYN = {
    "hydraulic": 2.23e-6,  # Texaco Aircraft Hydraulic Oil AA
    "10W": 7.94e-6,
    "20W": 16.9e-6,  # "SAE 20 & 20W"
    "30": 26.6e-6,
    "40": 44.1e-6,
}


class ReleaseRow(NamedTuple):
    """One run of Table 4: initial displacement [in], first overshoot [%], oil, holes.

    Parameters
    ----------
    displacement_in : float
        Initial displacement [in].
    overshoot_percent : float
        First overshoot [%].
    oil : str
        The oil, a key of :data:`VISCOSITY_REYN`.
    holes : int
        Number of orifice holes of the piston.
    """

    displacement_in: float
    overshoot_percent: float
    oil: str
    holes: int


#: Table 4 (release from a displaced position)
RELEASE_TESTS = (
    ReleaseRow(0.86, 40, "hydraulic", 18),
    ReleaseRow(1.55, 43, "hydraulic", 18),
    ReleaseRow(0.86, 15, "10W", 18),
    ReleaseRow(1.81, 15, "10W", 18),
    ReleaseRow(1.0, 43, "10W", 24),
    ReleaseRow(1.98, 50, "10W", 24),
    ReleaseRow(0.69, 25, "20W", 24),
    ReleaseRow(1.98, 27, "20W", 24),
    ReleaseRow(1.50, 6, "30", 24),
    ReleaseRow(1.88, 7, "30", 24),
    ReleaseRow(1.50, 0, "40", 24),
)


class ComfortRow(NamedTuple):
    """One row of Table 5 (Appendix B): cam speed [cpm], stroke [in], the cycloidal cam's maxima
    (jerk [in/s^3], acceleration [in/s^2], velocity [in/s]) and the subjects' answers A-E.

    Parameters
    ----------
    frequency_cpm : float
        Cam speed [cycles/min].
    stroke_in : float
        Cam stroke [in].
    max_jerk : float
        Maximum jerk of the cycloidal cam [in/s^3].
    max_acceleration : float
        Maximum acceleration of the cycloidal cam [in/s^2].
    max_velocity : float
        Maximum velocity of the cycloidal cam [in/s].
    a, b, c, d, e : int
        How many subjects gave each of the answers A-E.
    """

    frequency_cpm: float
    stroke_in: float
    max_jerk: float
    max_acceleration: float
    max_velocity: float
    a: int
    b: int
    c: int
    d: int
    e: int


#: Table 5 as printed (the 175 cpm row's 633 in/s^2 is probably 63.3; the 150 cpm row repeats the
#: 120 cpm, 0.30 in maxima: docs/thesis-notes.md, 'Table 5', and the comfort tests)
COMFORT_SURVEY = (
    ComfortRow(50, 0.30, 55.6, 5.2, 0.99, 0, 2, 8, 0, 0),
    ComfortRow(50, 0.56, 106, 9.9, 1.88, 2, 1, 7, 0, 0),
    ComfortRow(60, 0.56, 178, 14.2, 2.26, 1, 3, 5, 1, 0),
    ComfortRow(72, 0.30, 162, 10.8, 1.43, 5, 1, 4, 0, 0),
    ComfortRow(72, 0.56, 307, 20.4, 2.72, 1, 0, 1, 0, 0),
    ComfortRow(72, 0.80, 435, 28.9, 3.84, 3, 1, 3, 2, 2),
    ComfortRow(72, 1.25, 680, 45.3, 6.0, 5, 2, 13, 2, 2),
    ComfortRow(105, 1.25, 2110, 96.2, 8.75, 0, 0, 3, 3, 1),
    ComfortRow(120, 0.30, 750, 29.8, 2.35, 1, 1, 6, 1, 1),
    ComfortRow(120, 0.56, 1420, 56.7, 4.52, 0, 1, 7, 2, 0),
    ComfortRow(120, 0.80, 2010, 80.2, 6.39, 0, 0, 5, 4, 1),
    ComfortRow(144, 1.25, 5440, 181, 12.0, 0, 0, 2, 1, 2),
    ComfortRow(150, 0.30, 750, 29.8, 2.38, 0, 0, 1, 0, 1),
    ComfortRow(175, 0.30, 2320, 633, 3.47, 1, 0, 5, 0, 0),
)
