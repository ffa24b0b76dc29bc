"""Index layout of the packed arrays the compiled kernel reads.

The kernel takes only floats and arrays.  Every physical record (vehicle, damper, valve, road)
is packed into one flat ``float64`` parameter vector by :mod:`smoothride.solvers.packing`; this
module is the single place that fixes where each number lives.  All values are SI.

State vector of the quarter car (``N_STATES`` entries)::

    0 x      body displacement from static equilibrium [m]
    1 vx     body velocity [m/s]
    2 y      wheel displacement from static equilibrium [m]
    3 vy     wheel velocity [m/s]
    4 r1     opening of the valve opened by upward wheel acceleration [m]
    5 vr1    its velocity [m/s]
    6 r2     opening of the valve opened by downward wheel acceleration [m]
    7 vr2    its velocity [m/s]
    8 e      energy dissipated by the damper since t = 0 [J]

States 4-7 are the damper's internal states: the valves' above for the inertial-valve damper;
for a semi-active damper state 4 is its actual damping coefficient c [N s/m] (the actuator's
lag state, ``S_COEFF``); for the series inerter state 4 is the inerter's relative velocity q
[m/s], compression positive (``S_INERTER_VELOCITY``).  States a damper does not have stay 0.

Modes: one integer per valve; for a semi-active damper mode 0 is the branch its law commands
(``SA_MIN``, ``SA_MAX``, ``SA_FOLLOW``, or ``SA_SLIDE`` while an acceleration-driven law slides on
its switching surface) and mode 1 its rate limit's regime (``RATE_FREE``, ``RATE_UP``,
``RATE_DOWN``; ``RATE_FREE`` while sliding), held within a step and switched at located events
like the valves'.
"""

from __future__ import annotations

# --- state -------------------------------------------------------------------------------
S_X, S_VX, S_Y, S_VY = 0, 1, 2, 3
S_R1, S_VR1, S_R2, S_VR2 = 4, 5, 6, 7
S_E = 8
N_STATES = 9
S_COEFF = S_R1  # semi-active: the actual damping coefficient [N s/m]
S_INERTER_VELOCITY = S_R1  # series inerter: its relative velocity q [m/s]

N_VALVES = 2  # the valve opened by upward wheel acceleration (states 4, 5), its mirror image (6, 7)
# valve modes (one integer per valve)
FREE, AT_CLOSED_STOP, AT_OPEN_STOP = 0, 1, 2
# semi-active branches (mode 0) and rate-limit regimes (mode 1)
SA_MIN, SA_MAX, SA_FOLLOW = 0, 1, 2
SA_SLIDE = 3  # sliding on the ADD / SH-ADD switching surface (Filippov; kernel.concepts.sliding_rate)
RATE_FREE, RATE_UP, RATE_DOWN = 0, 1, 2

# --- vehicle ------------------------------------------------------------------------------
P_M1 = 0  # sprung mass [kg]
P_M2 = 1  # unsprung mass [kg]
P_K = 2  # suspension spring rate [N/m]
P_KT = 3  # tire rate [N/m]
P_G = 4  # gravitational acceleration [m/s^2]
P_LIFT = 5  # 1.0 when the tire cannot pull (wheel lift-off modelled), else 0.0
# --- orifice damper (eq. 2.5) ---------------------------------------------------------------
P_A = 6  # effective piston area [m^2]
P_AC = 7  # fixed orifice area [m^2]
P_CV = 8  # viscous coefficient Cv [N s/m]
P_CB = 9  # Bernoulli coefficient Cb [N s^2/m^2]
P_COMP = 10  # force factor in compression (V > 0) [-]
P_REB = 11  # force factor in rebound (V < 0) [-]
P_FC = 12  # Coulomb friction force [N]
P_VC = 13  # friction regularisation velocity [m/s]
P_FBO = 14  # blow-off force (set pressure x piston area) [N]; inf when absent
P_BOR = 15  # slope of the force-velocity law above blow-off, relative to below [-]
# --- derived by packing.pack from the entries above (never set on their own) ----------------
# reciprocals, so that the right-hand side multiplies instead of dividing (a division costs
# several multiplications in the vectorised batch kernel)
P_INV_M1 = 16  # 1 / sprung mass [1/kg]
P_INV_M2 = 17  # 1 / unsprung mass [1/kg]
# --- valves (eqs. 2.6-2.8): block of N_VALVE_PARAMS from P_VALVE1 and P_VALVE2 ----------------
P_VALVE1 = 18
N_VALVE_PARAMS = 8
P_VALVE2 = P_VALVE1 + N_VALVE_PARAMS
V_ON = 0  # 1.0 when the valve exists
V_P = 1  # area gain P = Av_max / r_max [m^2/m]
V_RMAX = 2  # travel to the open stop r_max [m]
V_W2 = 3  # K / M [1/s^2]
V_CM = 4  # C / M [1/s]
V_ATH = 5  # opening threshold acceleration (f_i -/+ M g) / M [m/s^2]
V_FVC = 6  # f_v / M with the flow opening the valve [1/m]
V_FVR = 7  # f_v / M with the flow pressing it shut [1/m]
# --- road ---------------------------------------------------------------------------------
P_ROAD = P_VALVE2 + N_VALVE_PARAMS
R_KIND = 0
R_HEIGHT = 1  # step / ramp / bump height, sine amplitude [m]
R_T0 = 2  # start time [s]
R_RATE = 3  # ramp rise velocity [m/s]; sine angular frequency [rad/s]; bump duration [s]
R_PHASE = 4  # sine phase [rad]
N_ROAD_PARAMS = 5
# --- damper concepts (smoothride.dampers.linear, .semi_active, .inerter) ----------------------
P_CONCEPT = P_ROAD + N_ROAD_PARAMS
P_KIND = P_CONCEPT  # DAMPER_* below: which force law the damper has
P_C = P_CONCEPT + 1  # linear damping coefficient c [N s/m] (linear damper, the inerters' damper)
P_B = P_CONCEPT + 2  # inertance b [kg]
P_INERTER_GAIN = P_CONCEPT + 3  # 1 / (1 + b (1/m1 + 1/m2)) [-] (parallel inerter; 1 without)
P_INV_B = P_CONCEPT + 4  # 1 / b [1/kg] (series inerter)
P_LAW = P_CONCEPT + 5  # LAW_* below (semi-active)
P_CMIN = P_CONCEPT + 6  # smallest damping coefficient c_min [N s/m]
P_CMAX = P_CONCEPT + 7  # largest damping coefficient c_max [N s/m]
P_GAIN = P_CONCEPT + 8  # c_sky or c_ground of the continuous laws [N s/m]; 0 for two-state
P_ALPHA = P_CONCEPT + 9  # crossover frequency of the mixed skyhook-ADD law [rad/s]
P_LAG = P_CONCEPT + 10  # actuator bandwidth 2 pi f_a [rad/s]
P_RATE_LIMIT = P_CONCEPT + 11  # largest |dc/dt| [N s/m per s]; inf without a limit
N_CONCEPT_PARAMS = 12
N_PARAMS = P_CONCEPT + N_CONCEPT_PARAMS

DAMPER_ORIFICE, DAMPER_LINEAR, DAMPER_SEMI_ACTIVE, DAMPER_INERTER_PARALLEL, DAMPER_INERTER_SERIES = 0, 1, 2, 3, 4
LAW_FIXED, LAW_SKYHOOK, LAW_GROUNDHOOK, LAW_ADD, LAW_SH_ADD = 0, 1, 2, 3, 4

ROAD_STEP, ROAD_RAMP, ROAD_SINE, ROAD_BUMP, ROAD_SAMPLED = 0, 1, 2, 3, 4

# --- per-sample outputs of kernel.outputs ----------------------------------------------------
O_ACC_BODY = 0  # body acceleration [m/s^2]
O_ACC_WHEEL = 1  # wheel acceleration [m/s^2]
O_JERK = 2  # body jerk [m/s^3]
O_FORCE = 3  # damper force on the body, upward positive [N]
O_RATIO = 4  # orifice ratio m = A / (Ac + Av) [-]; 0 for the damper concepts
O_ROAD = 5  # road height z [m]
O_TIRE = 6  # total tire force (static load included) [N]

N_OUTPUTS = 7

# --- batch metrics (one row per case from kernel.batch.integrate_batch) ---------------------
M_MAX_X = 0  # maximum body displacement [m]
M_MAX_ACC = 1
M_T_MAX_ACC = 2
M_MIN_ACC = 3
M_T_MIN_ACC = 4
M_MAX_JERK = 5
M_T_MAX_JERK = 6
M_MIN_JERK = 7
M_T_MIN_JERK = 8
M_SUM_ACC2 = 9  # sum of squared body acceleration over the measured samples
M_SUM_JERK2 = 10
M_MAX_TRAVEL = 11  # max |y - x| [m]
M_MAX_DYN_TIRE = 12  # max |tire force - static load| [N]
M_ENERGY = 13  # energy dissipated by the damper [J]
M_MAX_R1 = 14  # largest opening of valve 1 [m]
M_LIFTOFF = 15  # 1.0 if the tire force reached zero
M_N_SAMPLES = 16  # samples measured (those at or after the measurement's start)
M_MIN_TIRE = 17  # smallest total tire force [N]
M_FINAL_ROAD = 18
M_MAX_R2 = 19
M_MIN_X = 20  # minimum body displacement [m]
# the ride measures, over the measured samples (t >= the measurement's start, M_START): ISO 2631-1's
# Wk-weighted body acceleration a_w (its filter's sections and states below), tyre load and travel
M_START = 21  # the measurement's start [s]
M_DT = 22  # the sample interval [s]
M_SUM_AW2 = 23  # sum of a_w^2 [m^2/s^4]
M_SUM_AW4 = 24  # sum of a_w^4 [m^4/s^8]
M_MAX_AW = 25  # max |a_w| [m/s^2]
M_SUM_DYN_TIRE2 = 26  # sum of (tire force - static load)^2 [N^2]
M_PEAK_DYN_TIRE = 27  # max |tire force - static load| [N]
M_N_LIFTOFF = 28  # samples with the total tire force <= 0
M_SUM_TRAVEL2 = 29  # sum of (y - x)^2 [m^2]
M_PEAK_TRAVEL = 30  # max |y - x| [m]
# the running r.m.s. of a_w (ISO 2631-1 clause 6.3.1, linear, tau = RUNNING_TIME, N = tau / dt
# samples): the squares of a_w are summed in blocks of B samples, the last K + 1 on a ring kept
# beside the metrics (N = K B + R, 0 <= R < B; kernel.metrics.metrics_update, running_update)
M_RUN_BLOCK = 31  # B, samples per block
M_RUN_BLOCKS = 32  # K, whole blocks per window
M_RUN_PART = 33  # sum of a_w^2 over the block being filled
M_RUN_FILL = 34  # samples in that block
M_RUN_POS = 35  # ring position of the oldest block (the next one written)
M_RUN_DONE = 36  # blocks completed
M_RUN_SUM = 37  # sum of a_w^2 over the K - 1 latest whole blocks
M_RUN_MAX = 38  # the largest sum of a_w^2 over a full window ending at a sample
M_N_ALL = 39  # samples so far (measured or not)
M_PREV_ACC = 40  # the body acceleration at the previous sample [m/s^2]
M_PREV_JERK = 41  # the body jerk there [m/s^3]
M_JERK_JUMP = 42  # the largest change of body jerk from one sample to the next, into a measured sample [m/s^3]
M_RUN_NEAR = 43  # the whole block K back (the window's first, in part) [m^2/s^4]
M_RUN_FAR = 44  # the block before it (in the window while the block being filled holds fewer than R)
M_RUN_REST = 45  # R
M_RUN_WINDOW = 46  # N, samples per window
M_WK_STATE = 47  # the weighting filter's WK_STATES states (kernel.metrics.weighted)
WK_STATES = 8  # four second-order sections
N_METRICS = M_WK_STATE + WK_STATES

# --- the weighting filter of a case (its exact discretisation at the case's step) ----------------
# the states are modal: pairs (a mode's two states, WK_STATES / 2 of them) that the transition
# over a step mixes only within the pair
F_PHI = 0  # state transition over a step: per pair its 2 x 2 block, row by row
F_GAMMA = F_PHI + 2 * WK_STATES  # input matrix, WK_STATES x 4, row by row: the step's start
# and end accelerations and jerks (a0, a0', a1, a1'), whose cubic Hermite interpolant is its input
F_C = F_GAMMA + WK_STATES * 4  # output row: a_w = C z
N_FILTER = F_C + WK_STATES
#: ISO 2631-1's running r.m.s. integration time tau [s] (clause 6.3.1: 1 s)
RUNNING_TIME = 1.0
#: the blocks a running window's ring holds, at most (K + 1): a window of N samples sums them in
#: blocks of B = ceil(N / (RUN_RING - 1)); the window ending at a sample is the block being filled,
#: the K - 1 whole blocks before it and the share of the one or two oldest blocks that lies inside
#: the window, taken as even within those (exact for B = 1, N < RUN_RING).  Why not every sample:
#: a block closed at every step costs more than the rest of the ride measures together (the ring is
#: read and written lane by lane)
RUN_RING = 256
