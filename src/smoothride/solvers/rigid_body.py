"""Fixed-step RK4 of a rigid-body vehicle (half or full car) on its corners' quarter-car kernels."""

from __future__ import annotations

import numpy as np

from smoothride.errors import ParameterError, SolverError
from smoothride.response import VehicleResponse
from smoothride.solvers import modes
from smoothride.solvers.packing import pack
from smoothride.solvers.steps import step_count
from smoothride.validation import positive
from smoothride.vehicles import RigidBodyVehicle


def _track_arrays(packed) -> tuple[np.ndarray, np.ndarray]:
    """Stack the sample arrays of each track into rows, padding each past its end (held)."""
    rows = [(rt, rz) for _, rt, rz in packed]
    n = max(rt.size for rt, _ in rows)
    times = np.empty((len(rows), n))
    heights = np.empty((len(rows), n))
    for i, (rt, rz) in enumerate(rows):
        times[i, : rt.size], heights[i, : rt.size] = rt, rz
        times[i, rt.size:] = rt[-1] + 1.0 + np.arange(n - rt.size)
        heights[i, rt.size:] = rz[-1]
    return times, heights


def run(vehicle: RigidBodyVehicle, road, duration: float, speed: float | None = None,
        dt: float | None = None, right_road=None, label: str = "") -> VehicleResponse:
    """Drive ``vehicle`` over ``road`` (met by the front axle at the road's times) for ``duration`` [s].

    Parameters
    ----------
    vehicle : RigidBodyVehicle
        The half or full car.
    road : road input
        What the front axle meets (:mod:`smoothride.roads`).
    duration : float
        Simulated time [s].
    speed : float or None
        Vehicle speed [m/s]: corner c meets the road (l_front - l_c)/speed later.  ``None``: all
        corners at once (infinite speed).
    dt : float or None
        RK4 step [s]; default 1/300 of the fastest corner mode's period (the thesis's rule).
    right_road : road or None
        What the right-hand corners (lateral < 0) meet, when the tracks differ (e.g. the two
        tracks of :func:`smoothride.roads.iso8608.road_tracks`); default ``road``.
    label : str
        Name of the run.

    Returns
    -------
    VehicleResponse
        The time histories.
    """
    from smoothride.kernel import vehicle as K

    if not isinstance(vehicle, RigidBodyVehicle):
        raise ParameterError(f"vehicle must be a RigidBodyVehicle, got {type(vehicle).__name__}")
    duration = positive("duration", duration, "s")
    cars = vehicle.corner_cars()
    for car in cars:
        if car.damper.orifice_damper is None:
            raise ParameterError(f"the rigid-body kernel takes orifice and inertial-valve dampers only, not "
                                 f"{type(car.damper).__name__}; simulate a QuarterCar for the damper concepts")
    steps = [modes.checked_step(car, dt) for car in cars]
    h = min(steps)
    tracks = [1 if (right_road is not None and c.lateral < 0) else 0 for c in vehicle.corners]
    packed = [pack(car, right_road if t else road) for car, t in zip(cars, tracks)]
    pc = np.concatenate([p for p, _, _ in packed])
    rt, rz = _track_arrays([packed[tracks.index(t)] for t in sorted(set(tracks))] if right_road is not None
                           else [packed[0]])
    front = max(c.longitudinal for c in vehicle.corners)
    if speed is not None:
        positive("speed", speed, "m/s")
    geo = np.array([[c.longitudinal, c.lateral, 0.0 if speed is None else (front - c.longitudinal) / speed,
                     t if right_road is not None and 1 in tracks else 0]
                    for c, t in zip(vehicle.corners, tracks)], dtype=float)
    pb = np.array([vehicle.body_mass, vehicle.pitch_inertia, vehicle.roll_inertia])
    s0 = np.zeros(K.n_states(len(cars)))
    times, states, outs = K.integrate(s0, pb, pc, geo, rt, rz, h, step_count(duration, h))
    if not np.all(np.isfinite(states)):
        raise SolverError(f"the solution became non-finite; try a smaller dt than {h:g} s")
    sig = {
        "heave_displacement": states[:, K.X_Z], "heave_velocity": states[:, K.X_VZ],
        "heave_acceleration": outs[:, K.Y_ACC], "heave_jerk": outs[:, K.Y_JERK],
        "pitch": states[:, K.X_TH], "pitch_rate": states[:, K.X_VTH],
        "pitch_acceleration": outs[:, K.Y_PITCH_ACC], "pitch_jerk": outs[:, K.Y_PITCH_JERK],
        "roll": states[:, K.X_PH], "roll_rate": states[:, K.X_VPH],
        "roll_acceleration": outs[:, K.Y_ROLL_ACC], "roll_jerk": outs[:, K.Y_ROLL_JERK],
    }
    for i, c in enumerate(vehicle.corners):
        b = K.N_BODY_STATES + i * K.N_CORNER_STATES
        q = K.N_BODY_OUTPUTS + i * K.N_CORNER_OUTPUTS
        sig[f"{c.name}.wheel_displacement"] = states[:, b + K.C_Y]
        sig[f"{c.name}.wheel_velocity"] = states[:, b + K.C_VY]
        sig[f"{c.name}.wheel_acceleration"] = outs[:, q + K.Q_WHEEL_ACC]
        sig[f"{c.name}.damper_force"] = outs[:, q + K.Q_FORCE]
        sig[f"{c.name}.tire_force"] = outs[:, q + K.Q_TIRE]
        sig[f"{c.name}.road_height"] = outs[:, q + K.Q_ROAD]
        sig[f"{c.name}.damper_energy"] = states[:, b + K.C_E]
        u = sig["heave_displacement"] + c.longitudinal * sig["pitch"] + c.lateral * sig["roll"]
        sig[f"{c.name}.suspension_travel"] = sig[f"{c.name}.wheel_displacement"] - u
        if c.damper.has_valve:
            sig[f"{c.name}.valve_opening"] = states[:, b + K.C_R1]
    return VehicleResponse(times, sig, {"solver": "rk4", "dt": h, "speed": speed, "delays": geo[:, 2].tolist()}, label)
