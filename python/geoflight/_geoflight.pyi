"""
geoflight: SO(3) geometric control, momentum-based estimation and APF obstacle avoidance for quadrotors (NED world frame, FRD body frame, SI units).
"""
from __future__ import annotations
import numpy
import typing
__all__: list[str] = ['AllocationResult', 'Allocator', 'ApfForce', 'ApfParams', 'AttractiveParams', 'ControllerOutput', 'ControllerParams', 'DynamicApfParams', 'EstimatorSettings', 'EstimatorStatus', 'ExternalWrench', 'FlatReference', 'FlightEnvelopeParams', 'FlightResult', 'GeometricController', 'GeometricGains', 'LidarParams', 'MassEstimator', 'MassEstimatorParams', 'MinJerkTrajectory', 'Mission', 'ObstacleInfluence', 'OccupancyMapParams', 'OfflinePlannerParams', 'OnlineApfParams', 'OnlineSettings', 'QuadrotorParams', 'QuadrotorSim', 'RepulsiveParams', 'RigidBodyState', 'Rotor', 'Scenario', 'ScenarioError', 'SimParams', 'SurfacePointSource', 'TimedWaypoint', 'Wrench', 'WrenchEstimator', 'WrenchEstimatorInput', 'WrenchEstimatorParams', 'accepted_keys', 'ardrone', 'attractive_force', 'attractive_potential', 'attractive_potential_conic', 'attractive_potential_quadratic', 'butterworth_coefficients', 'butterworth_gains', 'coefficients_from_gains', 'data_directory', 'discretise_cylinder_surface', 'gains_from_coefficients', 'is_hurwitz', 'kDefaultEtaMin_m', 'kMaxEstimatorOrder', 'kStatusHeadingSingular', 'kStatusNonfiniteReference', 'kStatusNonfiniteState', 'kStatusOk', 'kStatusPositionErrorSaturated', 'kStatusThrustClamped', 'kStatusTiltLimited', 'kStatusVelocityErrorSaturated', 'load_scenario', 'parse_scenario', 'plus_layout', 'repulsive_force', 'repulsive_magnitude', 'repulsive_potential', 'run', 'total_force']
class AllocationResult:
    """
    What Allocator.allocate computed: rotor speeds within their limits, the wrench they produce and what could not be allocated.
    """
    def __copy__(self) -> AllocationResult:
        ...
    def __deepcopy__(self, memo: dict) -> AllocationResult:
        ...
    def __init__(self) -> None:
        """
        zero speeds, zero wrenches, no limit flags
        """
    def __repr__(self) -> str:
        ...
    def saturated(self) -> bool:
        """
        thrust_limited or roll_pitch_limited or yaw_limited
        """
    @property
    def achieved(self) -> Wrench:
        """
        the wrench those speeds produce: u_T_N (N, along -z_b), tau_Nm (N m, body FRD)
        """
    @achieved.setter
    def achieved(self, arg0: Wrench) -> None:
        ...
    @property
    def demand_nonfinite(self) -> bool:
        """
        a non-finite demand component was replaced by zero
        """
    @demand_nonfinite.setter
    def demand_nonfinite(self, arg0: bool) -> None:
        ...
    @property
    def roll_pitch_limited(self) -> bool:
        """
        the roll/pitch torque was scaled down along its own direction
        """
    @roll_pitch_limited.setter
    def roll_pitch_limited(self, arg0: bool) -> None:
        ...
    @property
    def saturated_rotors(self) -> int:
        """
        bit set: bit i set when rotor i sits at its min or max speed
        """
    @saturated_rotors.setter
    def saturated_rotors(self, arg0: int) -> None:
        ...
    @property
    def speed_radps(self) -> numpy.ndarray[numpy.float64[4, 1]]:
        """
        commanded rotor speeds, rad/s, within each rotor's [speed_min, speed_max]
        """
    @speed_radps.setter
    def speed_radps(self, arg1: numpy.ndarray[numpy.float64[4, 1]]) -> None:
        ...
    @property
    def thrust_limited(self) -> bool:
        """
        the total thrust was moved to the feasible value nearest the demand
        """
    @thrust_limited.setter
    def thrust_limited(self, arg0: bool) -> None:
        ...
    @property
    def unallocated(self) -> Wrench:
        """
        demanded minus achieved wrench (N; N m, body FRD); zero when the demand was feasible
        """
    @unallocated.setter
    def unallocated(self, arg0: Wrench) -> None:
        ...
    @property
    def yaw_limited(self) -> bool:
        """
        the yaw torque was (partly) given up
        """
    @yaw_limited.setter
    def yaw_limited(self, arg0: bool) -> None:
        ...
class Allocator:
    """
    Inverse of eq. (4): wrench (u_T, tau) -> rotor speeds within the rotor speed limits. When the demand cannot be met exactly, roll/pitch torque is kept first, then the total thrust (the feasible value nearest the demand), and yaw torque is given up first (PX4's mixer priorities); what could not be allocated is reported.
    """
    @staticmethod
    def check(vehicle: QuadrotorParams) -> typing.Any:
        """
        None when an Allocator can be built for `vehicle`, else the first offending field
        """
    def __copy__(self) -> Allocator:
        ...
    def __deepcopy__(self, memo: dict) -> Allocator:
        ...
    def __init__(self, vehicle: QuadrotorParams) -> None:
        """
        Raises ValueError (naming the field) unless the vehicle passes its check and every rotor carries a share of a pure thrust demand.
        """
    def allocate(self, demand: Wrench | ControllerOutput) -> AllocationResult:
        """
        Wrench (u_T_N in N along -z_b, tau_Nm in N m body FRD), or a ControllerOutput's wrench -> AllocationResult (a copy, yours to keep). Exact when feasible; otherwise thrust, then roll/pitch, then yaw.
        """
    def matrix(self) -> numpy.ndarray[numpy.float64[4, 4]]:
        """
        eq. (4) (a copy): [tau_x, tau_y, tau_z, u_T] = A [w_1^2 .. w_4^2], N m and N per (rad/s)^2
        """
    def thrust_max_N(self) -> float:
        """
        largest total thrust reachable with zero torque, N
        """
    def thrust_min_N(self) -> float:
        """
        least total thrust reachable with zero torque, N
        """
    def wrench_from_speeds(self, speeds_radps: numpy.ndarray[numpy.float64[4, 1]]) -> Wrench:
        """
        Eq. (4) forward: four rotor speeds (rad/s) -> Wrench (N; N m, body FRD)
        """
class ApfForce:
    """
    The terms of the total force, eq. (22) (world NED).
    """
    def __copy__(self) -> ApfForce:
        ...
    def __deepcopy__(self, memo: dict) -> ApfForce:
        ...
    def __init__(self) -> None:
        """
        zero forces, no obstacle in range
        """
    @property
    def attractive(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        f_a or f_b of eq. (18)
        """
    @attractive.setter
    def attractive(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def inside(self) -> bool:
        """
        the vehicle's centre is inside some obstacle
        """
    @inside.setter
    def inside(self, arg0: bool) -> None:
        ...
    @property
    def min_eta_m(self) -> float:
        """
        smallest clearance in range, m (+inf if none)
        """
    @min_eta_m.setter
    def min_eta_m(self, arg0: float) -> None:
        ...
    @property
    def obstacles_in_range(self) -> int:
        """
        obstacles (or surface points) in range
        """
    @obstacles_in_range.setter
    def obstacles_in_range(self, arg0: int) -> None:
        ...
    @property
    def repulsive(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        sum over i of f_r_i, eq. (20)
        """
    @repulsive.setter
    def repulsive(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def total(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        F_total, eq. (22)
        """
    @total.setter
    def total(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
class ApfParams:
    """
    Gains of the total force (eq. 22): attraction, the default repulsion and the eta clamp of eq. (20).
    """
    def __copy__(self) -> ApfParams:
        ...
    def __deepcopy__(self, memo: dict) -> ApfParams:
        ...
    def __init__(self) -> None:
        """
        the defaults of AttractiveParams and RepulsiveParams, eta_min_m = kDefaultEtaMin_m
        """
    def check(self) -> typing.Any:
        """
        None when valid, else the first offending field and what was expected
        """
    def validate(self) -> None:
        """
        raises ValueError naming the first offending field
        """
    @property
    def attractive(self) -> AttractiveParams:
        """
        AttractiveParams
        """
    @attractive.setter
    def attractive(self, arg0: AttractiveParams) -> None:
        ...
    @property
    def eta_min_m(self) -> float:
        """
        smallest eta used in eq. (20), m
        """
    @eta_min_m.setter
    def eta_min_m(self, arg0: float) -> None:
        ...
    @property
    def repulsive(self) -> RepulsiveParams:
        """
        default RepulsiveParams (k_r, eta_0, gamma)
        """
    @repulsive.setter
    def repulsive(self, arg0: RepulsiveParams) -> None:
        ...
class AttractiveParams:
    """
    Attractive gain k_a (eqs. 14-18) and the error norm at which f_a hands over to f_b (eq. 18).
    """
    def __copy__(self) -> AttractiveParams:
        ...
    def __deepcopy__(self, memo: dict) -> AttractiveParams:
        ...
    @typing.overload
    def __init__(self) -> None:
        """
        k_a 0.8, switch distance 1 m (the paper)
        """
    @typing.overload
    def __init__(self, k_a: float, switch_distance_m: float = 1.0) -> None:
        """
        from its fields
        """
    def check(self) -> typing.Any:
        """
        None when valid, else the first offending field and what was expected
        """
    def validate(self) -> None:
        """
        raises ValueError naming the first offending field
        """
    @property
    def k_a(self) -> float:
        """
        attractive gain; f_a = k_a e, 1/s as a velocity command
        """
    @k_a.setter
    def k_a(self, arg0: float) -> None:
        ...
    @property
    def switch_distance_m(self) -> float:
        """
        |e| (m) where eq. (18) switches; the paper uses 1 m
        """
    @switch_distance_m.setter
    def switch_distance_m(self, arg0: float) -> None:
        ...
class ControllerOutput:
    """
    What one controller cycle computed, for logging and for the estimator.
    """
    def __copy__(self) -> ControllerOutput:
        ...
    def __deepcopy__(self, memo: dict) -> ControllerOutput:
        ...
    def __init__(self) -> None:
        """
        zero errors and command, R_d = identity, status kStatusOk
        """
    @property
    def F_d(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        desired thrust vector -A, world NED, N
        """
    @F_d.setter
    def F_d(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def R_d(self) -> numpy.ndarray[numpy.float64[3, 3]]:
        """
        desired attitude, eq. (8): desired body (FRD) to world (NED)
        """
    @R_d.setter
    def R_d(self, arg1: numpy.ndarray[numpy.float64[3, 3]]) -> None:
        ...
    @property
    def e_R(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        attitude error, eq. (10), body frame, dimensionless
        """
    @e_R.setter
    def e_R(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def e_omega(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        angular velocity error, eq. (10), body frame, rad/s
        """
    @e_omega.setter
    def e_omega(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def e_p(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        position error p - p_d, eq. (9), world NED, m (before saturation)
        """
    @e_p.setter
    def e_p(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def e_v(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        velocity error v - v_d, eq. (9), world NED, m/s
        """
    @e_v.setter
    def e_v(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def omega_d(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        desired body rates, in the R_d frame, rad/s
        """
    @omega_d.setter
    def omega_d(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def omega_dot_d(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        desired body angular acceleration, in the R_d frame, rad/s^2
        """
    @omega_dot_d.setter
    def omega_dot_d(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def status(self) -> int:
        """
        bit set of the guards that acted (kStatus* module constants); kStatusOk = 0
        """
    @status.setter
    def status(self, arg0: int) -> None:
        ...
    @property
    def wrench(self) -> Wrench:
        """
        the command: u_T_N (N, along -z_b) and tau_Nm (N m, body FRD)
        """
    @wrench.setter
    def wrench(self, arg0: Wrench) -> None:
        ...
class ControllerParams:
    """
    The geometric controller's gains, rates and limits (0 limits are filled from the rotors).
    """
    gains: GeometricGains
    inner_rate_hz: float
    max_approach_speed_mps: float
    max_tilt_rad: float
    max_velocity_error_mps: float
    outer_rate_hz: float
    def __copy__(self) -> ControllerParams:
        ...
    def __deepcopy__(self, memo: dict) -> ControllerParams:
        ...
    def __init__(self) -> None:
        ...
    def check(self) -> typing.Any:
        """
        None when valid, else the first offending field and what was expected
        """
    def validate(self) -> None:
        ...
    @property
    def max_approach_accel_mps2(self) -> float:
        """
        0 = from the vehicle
        """
    @max_approach_accel_mps2.setter
    def max_approach_accel_mps2(self, arg0: float) -> None:
        ...
    @property
    def thrust_max_N(self) -> float:
        """
        0 = from the rotors, inf = no guard
        """
    @thrust_max_N.setter
    def thrust_max_N(self, arg0: float) -> None:
        ...
    @property
    def thrust_min_N(self) -> float:
        """
        0 = from the rotors
        """
    @thrust_min_N.setter
    def thrust_min_N(self, arg0: float) -> None:
        ...
    @property
    def torque_max_Nm(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        body x, y, z; 0 = from the rotors
        """
    @torque_max_Nm.setter
    def torque_max_Nm(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
class DynamicApfParams:
    """
    apf_dynamic and apf_online: the APF stepped in the loop.
    """
    goal_tolerance_m: float
    max_speed_mps: float
    max_time_s: float
    def __copy__(self) -> DynamicApfParams:
        ...
    def __deepcopy__(self, memo: dict) -> DynamicApfParams:
        ...
    @property
    def apf(self) -> ApfParams:
        """
        the APF laws' parameters (eqs. 14-22)
        """
    @apf.setter
    def apf(self, arg0: ApfParams) -> None:
        ...
class EstimatorSettings:
    """
    The scenario's estimator section (eqs. 23-27).
    """
    adapt_mass: bool
    compensate: bool
    enabled: bool
    @property
    def cutoff_radps(self) -> float:
        """
        Butterworth cutoff, rad/s
        """
    @cutoff_radps.setter
    def cutoff_radps(self, arg0: float) -> None:
        ...
    @property
    def order(self) -> int:
        """
        r of eqs. (23)-(25)
        """
    @order.setter
    def order(self, arg0: int) -> None:
        ...
class EstimatorStatus:
    """
    What the wrench estimator did with the last sample.
    
    Members:
    
      kNotStarted : no sample yet: the next valid one anchors q(0)
    
      kOk : last sample accepted
    
      kInputRejected : last sample had a non-finite value or dt <= 0: estimate held
    
      kResultRejected : last update would have been non-finite (overflow): estimate held
    """
    __members__: typing.ClassVar[dict[str, EstimatorStatus]]  # value = {'kNotStarted': <EstimatorStatus.kNotStarted: 0>, 'kOk': <EstimatorStatus.kOk: 1>, 'kInputRejected': <EstimatorStatus.kInputRejected: 2>, 'kResultRejected': <EstimatorStatus.kResultRejected: 3>}
    kInputRejected: typing.ClassVar[EstimatorStatus]  # value = <EstimatorStatus.kInputRejected: 2>
    kNotStarted: typing.ClassVar[EstimatorStatus]  # value = <EstimatorStatus.kNotStarted: 0>
    kOk: typing.ClassVar[EstimatorStatus]  # value = <EstimatorStatus.kOk: 1>
    kResultRejected: typing.ClassVar[EstimatorStatus]  # value = <EstimatorStatus.kResultRejected: 3>
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: int) -> None:
        ...
    def __int__(self) -> int:
        ...
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: int) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ExternalWrench:
    """
    An external force f_e_N (world NED, N) and torque tau_e_Nm (body, N m).
    """
    def __copy__(self) -> ExternalWrench:
        ...
    def __deepcopy__(self, memo: dict) -> ExternalWrench:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, f_e_N: numpy.ndarray[numpy.float64[3, 1]] = ..., tau_e_Nm: numpy.ndarray[numpy.float64[3, 1]] = ...) -> None:
        ...
    @property
    def f_e_N(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        world frame, N
        """
    @f_e_N.setter
    def f_e_N(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def tau_e_Nm(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        body frame, N m
        """
    @tau_e_Nm.setter
    def tau_e_Nm(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
class FlatReference:
    """
    A flat-output reference: position p (m) and its derivatives v, a, j (jerk), s (snap) in the world frame (NED), heading yaw (rad) and its rate and acceleration.
    """
    def __copy__(self) -> FlatReference:
        ...
    def __deepcopy__(self, memo: dict) -> FlatReference:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, p: numpy.ndarray[numpy.float64[3, 1]] = ..., v: numpy.ndarray[numpy.float64[3, 1]] = ..., a: numpy.ndarray[numpy.float64[3, 1]] = ..., j: numpy.ndarray[numpy.float64[3, 1]] = ..., s: numpy.ndarray[numpy.float64[3, 1]] = ..., yaw: float = 0.0, yaw_rate: float = 0.0, yaw_acc: float = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def a(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        m/s^2
        """
    @a.setter
    def a(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def j(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        m/s^3
        """
    @j.setter
    def j(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def p(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        m
        """
    @p.setter
    def p(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def s(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        m/s^4
        """
    @s.setter
    def s(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def v(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        m/s
        """
    @v.setter
    def v(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def yaw(self) -> float:
        """
        rad
        """
    @yaw.setter
    def yaw(self, arg0: float) -> None:
        ...
    @property
    def yaw_acc(self) -> float:
        """
        rad/s^2
        """
    @yaw_acc.setter
    def yaw_acc(self, arg0: float) -> None:
        ...
    @property
    def yaw_rate(self) -> float:
        """
        rad/s
        """
    @yaw_rate.setter
    def yaw_rate(self, arg0: float) -> None:
        ...
class FlightEnvelopeParams:
    """
    What the references may ask of the vehicle.
    """
    max_tilt_rad: float
    thrust_fraction: float
    torque_fraction: float
    def __copy__(self) -> FlightEnvelopeParams:
        ...
    def __deepcopy__(self, memo: dict) -> FlightEnvelopeParams:
        ...
    @property
    def max_acceleration_mps2(self) -> float:
        """
        0: derived
        """
    @max_acceleration_mps2.setter
    def max_acceleration_mps2(self, arg0: float) -> None:
        ...
    @property
    def max_jerk_mps3(self) -> float:
        """
        0: derived
        """
    @max_jerk_mps3.setter
    def max_jerk_mps3(self, arg0: float) -> None:
        ...
    @property
    def max_snap_mps4(self) -> float:
        """
        0: derived
        """
    @max_snap_mps4.setter
    def max_snap_mps4(self, arg0: float) -> None:
        ...
class FlightResult:
    """
    One flight's results, as uav_sim writes them.
    """
    def to_dataframe(self):
        """
        The log as a pandas DataFrame, one column per log.csv column (needs pandas).
        """
    def write(self, out_dir: str) -> None:
        """
        writes log.csv, summary.json (and the map files) into out_dir, as uav_sim does
        """
    @property
    def lidar_hits(self) -> numpy.ndarray[numpy.float64]:
        """
        online missions: a sample of the lidar returns, (N, 3), m, NED
        """
    @property
    def log(self) -> dict:
        """
        log.csv as {column: 1-D array}
        """
    @property
    def log_array(self) -> numpy.ndarray[numpy.float64]:
        """
        log.csv's numbers, one row per sample (a copy)
        """
    @property
    def log_columns(self) -> list[str]:
        """
        log.csv's column names (SI units in the names)
        """
    @property
    def log_csv(self) -> str:
        """
        log.csv's text, byte for byte
        """
    @property
    def map_voxels(self) -> numpy.ndarray[numpy.float64]:
        """
        online missions: the occupied voxel centres at the end, (N, 3), m, NED
        """
    @property
    def summary(self) -> dict:
        """
        summary.json as a dict
        """
class GeometricController:
    """
    The SO(3) geometric controller, eqs. (8)-(13), in NED: the outer loop turns position/velocity errors into the thrust vector F_d and R_d with its feed-forward rates; the inner loop gives u_T and the body torque. The cycle methods return the ControllerOutput as a copy.
    """
    @staticmethod
    def check(nominal: QuadrotorParams, params: ControllerParams) -> typing.Any:
        """
        None when the controller can be built, else the first offending field
        """
    def __copy__(self) -> GeometricController:
        ...
    def __deepcopy__(self, memo: dict) -> GeometricController:
        ...
    def __init__(self, nominal: QuadrotorParams, params: ControllerParams) -> None:
        """
        `nominal` is what the controller believes about the vehicle (mass, inertia, gravity). Raises ValueError (naming the field) when the vehicle or the parameters fail their checks.
        """
    def achieved_thrust_N(self) -> float:
        """
        the thrust the outer loop's model uses, N
        """
    def mass_kg(self) -> float:
        """
        the mass eqs. (11)-(12) use, kg
        """
    def output(self) -> ControllerOutput:
        """
        the last cycle's ControllerOutput (a copy)
        """
    def params(self) -> ControllerParams:
        """
        the parameters (a copy), with the 0 thrust/torque limits filled from the rotors
        """
    def set_achieved_thrust(self, u_T_N: float | AllocationResult) -> None:
        """
        The thrust (N) the actuators actually produce for the last command, or an AllocationResult (its achieved.u_T_N, in one call): the outer loop's acceleration model uses it. Each inner cycle resets it to the command; non-finite values are ignored.
        """
    def set_compensation(self, f_e_hat_N: numpy.ndarray[numpy.float64[3, 1]], tau_e_hat_Nm: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        """
        Disturbance compensation: F_d gains +f_e_hat_N (world NED, N), tau loses tau_e_hat_Nm (body FRD, N m). Non-finite values are ignored.
        """
    def set_mass(self, mass_kg: float) -> None:
        """
        the mass (kg) used by eqs. (11)-(12) from now on; non-finite or non-positive values are ignored
        """
    def update(self, x: RigidBodyState, ref: FlatReference) -> ControllerOutput:
        """
        Both loops in one call (a controller run at a single rate): state x (RigidBodyState, NED/FRD), reference ref (FlatReference, NED) -> ControllerOutput (a copy)
        """
    def update_attitude(self, x: RigidBodyState, R_d: numpy.ndarray[numpy.float64[3, 3]], omega_d: numpy.ndarray[numpy.float64[3, 1]], omega_dot_d: numpy.ndarray[numpy.float64[3, 1]], u_T_N: float) -> ControllerOutput:
        """
        Attitude mode: the inner loop alone, tracking R_d (desired body FRD to world NED) with its rates omega_d (rad/s) and omega_dot_d (rad/s^2), both in the R_d frame, and a thrust u_T_N (N) along the current z_b -> ControllerOutput (a copy)
        """
    def update_inner(self, x: RigidBodyState) -> ControllerOutput:
        """
        Inner loop only (eqs. 10, 11, 13): u_T along the current attitude and the body torque -> ControllerOutput (a copy)
        """
    def update_outer(self, x: RigidBodyState, ref: FlatReference) -> None:
        """
        Outer loop only (eqs. 9, 11, 12, 8): thrust vector F_d, R_d and its feed-forward rates
        """
class GeometricGains:
    """
    Diagonal gains of eqs. (11) and (13), entries x, y, z (roll, pitch, yaw); defaults: the paper's Table I.
    """
    def __copy__(self) -> GeometricGains:
        ...
    def __deepcopy__(self, memo: dict) -> GeometricGains:
        ...
    def __init__(self) -> None:
        ...
    @property
    def K_R(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        N m
        """
    @K_R.setter
    def K_R(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def K_omega(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        N m s
        """
    @K_omega.setter
    def K_omega(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def K_p(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        N/m
        """
    @K_p.setter
    def K_p(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def K_v(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        N s/m
        """
    @K_v.setter
    def K_v(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
class LidarParams:
    """
    A ray-cast lidar (the paper's Table VII by default).
    """
    azimuth_max_rad: float
    azimuth_min_rad: float
    beams_per_layer: int
    seed: int
    def __copy__(self) -> LidarParams:
        ...
    def __deepcopy__(self, memo: dict) -> LidarParams:
        ...
    @property
    def layer_elevations_rad(self) -> list[float]:
        """
        a list, copied
        """
    @layer_elevations_rad.setter
    def layer_elevations_rad(self, arg0: list[float]) -> None:
        ...
    @property
    def noise_sigma_m(self) -> float:
        """
        Gaussian range noise; 0 disables
        """
    @noise_sigma_m.setter
    def noise_sigma_m(self, arg0: float) -> None:
        ...
    @property
    def range_max_m(self) -> float:
        """
        farther returns are dropped
        """
    @range_max_m.setter
    def range_max_m(self, arg0: float) -> None:
        ...
    @property
    def range_min_m(self) -> float:
        """
        closer returns are dropped
        """
    @range_min_m.setter
    def range_min_m(self, arg0: float) -> None:
        ...
    @property
    def rate_hz(self) -> float:
        """
        scan rate, Hz
        """
    @rate_hz.setter
    def rate_hz(self, arg0: float) -> None:
        ...
    @property
    def resolution_m(self) -> float:
        """
        range rounding; 0 disables
        """
    @resolution_m.setter
    def resolution_m(self, arg0: float) -> None:
        ...
class MassEstimator:
    """
    Online mass estimate from the estimated external force, eq. (27): m_real = m + f_ez / g (NED: f_ez > 0 for a heavier vehicle), reported once it has settled within a window.
    """
    def __copy__(self) -> MassEstimator:
        ...
    def __deepcopy__(self, memo: dict) -> MassEstimator:
        ...
    def __init__(self, params: MassEstimatorParams) -> None:
        """
        Raises ValueError (naming the field) when the parameters fail their check.
        """
    def converged(self) -> bool:
        """
        the last complete window met the settling criterion
        """
    def has_estimate(self) -> bool:
        """
        some window has settled (mass_kg() is an estimate)
        """
    def mass_kg(self) -> float:
        """
        the last settled value, kg; the nominal mass until one settles
        """
    def raw_mass_kg(self) -> float:
        """
        eq. (27) on the latest sample, unfiltered, kg
        """
    def reset(self) -> None:
        """
        back to the nominal mass, not converged
        """
    def update(self, f_e_hat_world_N: numpy.ndarray[numpy.float64[3, 1]], dt_s: float) -> None:
        """
        feed the estimated external force (world NED, N) of a step of dt_s seconds; non-finite samples are ignored
        """
class MassEstimatorParams:
    """
    Configuration of the mass estimate of eq. (27).
    """
    def __copy__(self) -> MassEstimatorParams:
        ...
    def __deepcopy__(self, memo: dict) -> MassEstimatorParams:
        ...
    def __init__(self) -> None:
        """
        nominal_mass_kg 0 (to be set), g 9.81, window 1 s, tolerance 1 g
        """
    def check(self) -> typing.Any:
        """
        None when valid, else the first offending field and what was expected
        """
    def validate(self) -> None:
        """
        raises ValueError naming the first offending field
        """
    @property
    def gravity_mps2(self) -> float:
        """
        g, m/s^2
        """
    @gravity_mps2.setter
    def gravity_mps2(self, arg0: float) -> None:
        ...
    @property
    def nominal_mass_kg(self) -> float:
        """
        m, the mass the estimator and controller assume, kg
        """
    @nominal_mass_kg.setter
    def nominal_mass_kg(self, arg0: float) -> None:
        ...
    @property
    def tolerance_kg(self) -> float:
        """
        largest spread of eq. (27) within a window to call it settled, kg
        """
    @tolerance_kg.setter
    def tolerance_kg(self, arg0: float) -> None:
        ...
    @property
    def window_s(self) -> float:
        """
        settling window length, s
        """
    @window_s.setter
    def window_s(self, arg0: float) -> None:
        ...
class MinJerkTrajectory:
    """
    Minimum-jerk trajectory through timed waypoints: piecewise quintic, C^4 at the interior knots, at rest (v = a = 0) at both ends. Positions are world NED (m), yaw in rad.
    """
    def __copy__(self) -> MinJerkTrajectory:
        ...
    def __deepcopy__(self, memo: dict) -> MinJerkTrajectory:
        ...
    def __init__(self, times_s: list[float], positions_m: typing.Any, yaw_rad: list[float] = []) -> None:
        """
        times_s: strictly increasing t_k (s); positions_m: p_k (world NED, m), an (N, 3) array or a list of 3-vectors; yaw_rad: psi_k (rad), empty (yaw 0 throughout) or one per waypoint, unwrapped so that each leg turns the short way. Raises ValueError naming the inconsistent field.
        """
    def end_time(self) -> float:
        """
        t_end, s
        """
    def evaluate(self, t: float) -> FlatReference:
        """
        FlatReference at time t (s): p, v, a, j, s (world NED) and yaw, yaw_rate, yaw_acc. Before the first and after the last time it holds that end point with zero derivatives.
        """
    def num_waypoints(self) -> int:
        """
        number of waypoints (knots)
        """
    def start_time(self) -> float:
        """
        t_0, s
        """
    def times(self) -> list[float]:
        """
        the knot times, s (a list, copied)
        """
class Mission:
    """
    The scenario's mission section (see docs/scenario_reference.md).
    """
    all_points: bool
    all_points_spacing_m: float
    goal_tolerance_m: float
    limits_enabled: bool
    planner_rate_hz: float
    settle_s: float
    stop_when_done: bool
    waypoint_spacing_s: float
    yaw_rad: float
    @property
    def dynamic(self) -> DynamicApfParams:
        """
        apf_dynamic's and apf_online's planner
        """
    @dynamic.setter
    def dynamic(self, arg0: DynamicApfParams) -> None:
        ...
    @property
    def goals(self) -> list[numpy.ndarray[numpy.float64[3, 1]]]:
        """
        APF missions: the goals in order, m (a list, copied)
        """
    @goals.setter
    def goals(self, arg0: list[numpy.ndarray[numpy.float64[3, 1]]]) -> None:
        ...
    @property
    def limits(self) -> FlightEnvelopeParams:
        """
        mission.limits
        """
    @limits.setter
    def limits(self, arg0: FlightEnvelopeParams) -> None:
        ...
    @property
    def offline(self) -> OfflinePlannerParams:
        """
        apf_offline's planner
        """
    @offline.setter
    def offline(self, arg0: OfflinePlannerParams) -> None:
        ...
    @property
    def online(self) -> OnlineSettings:
        """
        apf_online's lidar, map and repulsion
        """
    @online.setter
    def online(self, arg0: OnlineSettings) -> None:
        ...
    @property
    def type(self) -> str:
        """
        waypoints, apf_offline, apf_dynamic or apf_online
        """
    @type.setter
    def type(self, arg1: str) -> None:
        ...
    @property
    def waypoints(self) -> list[TimedWaypoint]:
        """
        waypoints missions (a list, copied)
        """
    @waypoints.setter
    def waypoints(self, arg0: list[TimedWaypoint]) -> None:
        ...
class ObstacleInfluence:
    """
    One obstacle in range, as a geometry source sees it: its clearance and nearest point.
    """
    def __copy__(self) -> ObstacleInfluence:
        ...
    def __deepcopy__(self, memo: dict) -> ObstacleInfluence:
        ...
    @typing.overload
    def __init__(self) -> None:
        """
        eta 0, nearest point at the origin, outside, default RepulsiveParams
        """
    @typing.overload
    def __init__(self, eta_m: float, nearest_m: numpy.ndarray[numpy.float64[3, 1]], inside: bool = False, params: RepulsiveParams = ...) -> None:
        """
        from its fields
        """
    @property
    def eta_m(self) -> float:
        """
        eta_i: clearance from the vehicle to the obstacle, m
        """
    @eta_m.setter
    def eta_m(self, arg0: float) -> None:
        ...
    @property
    def inside(self) -> bool:
        """
        the vehicle's centre is inside the obstacle
        """
    @inside.setter
    def inside(self, arg0: bool) -> None:
        ...
    @property
    def nearest_m(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        q_obs: nearest point on the obstacle, world NED, m
        """
    @nearest_m.setter
    def nearest_m(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def params(self) -> RepulsiveParams:
        """
        this obstacle's RepulsiveParams
        """
    @params.setter
    def params(self, arg0: RepulsiveParams) -> None:
        ...
class OccupancyMapParams:
    """
    The OctoMap built in flight from the lidar.
    """
    clamp_max: float
    clamp_min: float
    clear_along_no_returns: bool
    clear_stop_short_m: float
    ground_clearance_m: float
    insert_max_range_m: float
    occupancy_threshold: float
    prob_hit: float
    prob_miss: float
    reject_ground: bool
    def __copy__(self) -> OccupancyMapParams:
        ...
    def __deepcopy__(self, memo: dict) -> OccupancyMapParams:
        ...
    @property
    def clear_every_n_scans(self) -> int:
        """
        0 never clears
        """
    @clear_every_n_scans.setter
    def clear_every_n_scans(self, arg0: int) -> None:
        ...
    @property
    def clear_range_m(self) -> float:
        """
        free space is cleared this far
        """
    @clear_range_m.setter
    def clear_range_m(self, arg0: float) -> None:
        ...
    @property
    def resolution_m(self) -> float:
        """
        voxel edge, m
        """
    @resolution_m.setter
    def resolution_m(self, arg0: float) -> None:
        ...
class OfflinePlannerParams:
    """
    apf_offline: the APF path planned before the flight.
    """
    escape: bool
    goal_tolerance_m: float
    max_iterations: int
    max_time_s: float
    def __copy__(self) -> OfflinePlannerParams:
        ...
    def __deepcopy__(self, memo: dict) -> OfflinePlannerParams:
        ...
    @property
    def apf(self) -> ApfParams:
        """
        the APF laws' parameters (eqs. 14-22)
        """
    @apf.setter
    def apf(self, arg0: ApfParams) -> None:
        ...
class OnlineApfParams:
    """
    The repulsion of section VII-B from the map's voxels.
    """
    eta_min_m: float
    max_force: float
    max_rate_per_s: float
    vehicle_radius_m: float
    def __copy__(self) -> OnlineApfParams:
        ...
    def __deepcopy__(self, memo: dict) -> OnlineApfParams:
        ...
    @property
    def mode(self) -> str:
        """
        how the voxels' forces are combined (the names of the scenario key apf.mode)
        """
    @mode.setter
    def mode(self, arg1: str) -> None:
        ...
    @property
    def repulsive(self) -> RepulsiveParams:
        """
        k_r, eta_0, gamma for every voxel
        """
    @repulsive.setter
    def repulsive(self, arg0: RepulsiveParams) -> None:
        ...
    @property
    def smoothing_time_constant_s(self) -> float:
        """
        0: off
        """
    @smoothing_time_constant_s.setter
    def smoothing_time_constant_s(self, arg0: float) -> None:
        ...
class OnlineSettings:
    """
    apf_online missions: the sensors, the map and the repulsion.
    """
    altimeter_params: LidarParams
    apf: OnlineApfParams
    lidar: LidarParams
    map: OccupancyMapParams
    def __copy__(self) -> OnlineSettings:
        ...
    def __deepcopy__(self, memo: dict) -> OnlineSettings:
        ...
    @property
    def altimeter(self) -> bool:
        """
        the downward altimeter's returns enter the map
        """
    @altimeter.setter
    def altimeter(self, arg0: bool) -> None:
        ...
    @property
    def escape(self) -> bool:
        """
        the local-minimum escape (beyond the paper)
        """
    @escape.setter
    def escape(self, arg0: bool) -> None:
        ...
class QuadrotorParams:
    """
    Vehicle parameters: mass, inertia (body FRD), gravity and four rotors. The default is the paper's ArDrone body; ardrone() gives its X layout.
    """
    gravity_mps2: float
    mass_kg: float
    def __copy__(self) -> QuadrotorParams:
        ...
    def __deepcopy__(self, memo: dict) -> QuadrotorParams:
        ...
    def __init__(self) -> None:
        ...
    def allocation_matrix(self) -> numpy.ndarray[numpy.float64[4, 4]]:
        """
        eq. (4): [tau_x, tau_y, tau_z, u_T] = A [w_1^2 .. w_4^2]
        """
    def check(self) -> typing.Any:
        """
        None when valid, else the first offending field and what was expected
        """
    def validate(self) -> None:
        """
        raises ValueError naming the first offending field
        """
    @property
    def inertia_kgm2(self) -> numpy.ndarray[numpy.float64[3, 3]]:
        """
        3x3, body frame, kg m^2
        """
    @inertia_kgm2.setter
    def inertia_kgm2(self, arg1: numpy.ndarray[numpy.float64[3, 3]]) -> None:
        ...
    @property
    def rotors(self) -> list:
        """
        the four rotors (elements write through)
        """
    @rotors.setter
    def rotors(self, arg1: list[Rotor]) -> None:
        ...
class QuadrotorSim:
    """
    The plant: rigid body of eq. (5) in NED with first-order motor lag, integrated by fixed-step RK4 (dt_s of SimParams); the ground is the plane z = 0 (z > 0 is below ground). state() returns a copy.
    """
    @staticmethod
    def check(plant: QuadrotorParams, params: SimParams = ...) -> typing.Any:
        """
        None when the plant can be built, else the first offending field
        """
    def __copy__(self) -> QuadrotorSim:
        ...
    def __deepcopy__(self, memo: dict) -> QuadrotorSim:
        ...
    def __init__(self, plant: QuadrotorParams, params: SimParams = ...) -> None:
        """
        `plant` is the vehicle the simulator flies. Raises ValueError (naming the field) when the vehicle or the simulator parameters fail their checks.
        """
    def in_ground_contact(self) -> bool:
        """
        the last step ended on the ground (z >= 0)
        """
    def params(self) -> SimParams:
        """
        the simulator parameters (a copy)
        """
    def plant(self) -> QuadrotorParams:
        """
        the vehicle flown (a copy)
        """
    def reset(self, x: RigidBodyState, t_s: float = 0.0) -> None:
        """
        restart from state x (RigidBodyState, NED/FRD) at time t_s (s), ground contact cleared
        """
    def rotor_effectiveness(self) -> numpy.ndarray[numpy.float64[4, 1]]:
        """
        the four rotor effectiveness factors in [0, 1] (a copy)
        """
    def rotor_wrench(self, w: numpy.ndarray[numpy.float64[4, 1]]) -> numpy.ndarray[numpy.float64[4, 1]]:
        """
        eq. (4) with the rotor effectiveness: four rotor speeds (rad/s) -> [tau_x, tau_y, tau_z (N m, body FRD), u_T (N)]
        """
    def set_rotor_effectiveness(self, effectiveness: numpy.ndarray[numpy.float64[4, 1]]) -> None:
        """
        fault injection: rotor i gives effectiveness[i] of its nominal thrust and drag (1 healthy, 0 lost); clamped to [0, 1], non-finite entries ignored
        """
    def state(self) -> RigidBodyState:
        """
        the state (a copy): p, v world NED (m, m/s), R body FRD to world, omega body (rad/s), rotor speeds
        """
    def step(self, speed_cmd_radps: numpy.ndarray[numpy.float64[4, 1]] | AllocationResult, ext: ExternalWrench = ...) -> None:
        """
        One RK4 step of dt_s with four rotor speed commands (rad/s: an array or list of 4, or an AllocationResult, whose speed_radps are used without a NumPy round trip), clamped to the rotor limits (a non-finite one keeps the current speed), and a constant external wrench ext (f_e_N world NED, N; tau_e_Nm body FRD, N m)
        """
    def step_wrench(self, w: Wrench, ext: ExternalWrench = ...) -> None:
        """
        One RK4 step with ideal actuators: the Wrench (u_T_N in N along -z_b, tau_Nm in N m body FRD) applied as commanded and held over the step (non-finite components keep their previous value), with the constant external wrench ext
        """
    def time_s(self) -> float:
        """
        simulated time, s
        """
class RepulsiveParams:
    """
    Per-obstacle repulsion of eq. (19): gain k_r, range of influence eta0_m and exponent gamma.
    """
    def __copy__(self) -> RepulsiveParams:
        ...
    def __deepcopy__(self, memo: dict) -> RepulsiveParams:
        ...
    @typing.overload
    def __init__(self) -> None:
        """
        k_r 0.8, eta_0 2.5 m, gamma 3
        """
    @typing.overload
    def __init__(self, k_r: float, eta0_m: float = 2.5, gamma: int = 3) -> None:
        """
        from its fields
        """
    def check(self) -> typing.Any:
        """
        None when valid, else the first offending field and what was expected
        """
    def validate(self) -> None:
        """
        raises ValueError naming the first offending field
        """
    @property
    def eta0_m(self) -> float:
        """
        range of influence eta_0_i, m
        """
    @eta0_m.setter
    def eta0_m(self, arg0: float) -> None:
        ...
    @property
    def gamma(self) -> int:
        """
        exponent, 2 or 3 (the authors flew 3)
        """
    @gamma.setter
    def gamma(self, arg0: int) -> None:
        ...
    @property
    def k_r(self) -> float:
        """
        repulsive gain k_r_i
        """
    @k_r.setter
    def k_r(self, arg0: float) -> None:
        ...
class RigidBodyState:
    """
    The vehicle's state: position p (m) and velocity v (m/s) in the world frame (NED), attitude R (body FRD to world), body rates omega (rad/s, body frame) and the four rotor speeds (rad/s).
    """
    def __copy__(self) -> RigidBodyState:
        ...
    def __deepcopy__(self, memo: dict) -> RigidBodyState:
        ...
    @typing.overload
    def __init__(self) -> None:
        """
        2. __init__(self: geoflight._geoflight.RigidBodyState, p: numpy.ndarray[numpy.float64[3, 1]] = array([0., 0., 0.]), v: numpy.ndarray[numpy.float64[3, 1]] = array([0., 0., 0.]), R: numpy.ndarray[numpy.float64[3, 3]] = array([[1., 0., 0.],
               [0., 1., 0.],
               [0., 0., 1.]]), omega: numpy.ndarray[numpy.float64[3, 1]] = array([0., 0., 0.]), rotor_speed_radps: numpy.ndarray[numpy.float64[4, 1]] = array([0., 0., 0., 0.])) -> None
        """
    def __repr__(self) -> str:
        ...
    def all_finite(self) -> bool:
        ...
    @property
    def R(self) -> numpy.ndarray[numpy.float64[3, 3]]:
        """
        attitude: body (FRD) to world (NED) rotation
        """
    @R.setter
    def R(self, arg1: numpy.ndarray[numpy.float64[3, 3]]) -> None:
        ...
    @property
    def omega(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        body rates, body frame, rad/s
        """
    @omega.setter
    def omega(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def p(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        position, world NED, m
        """
    @p.setter
    def p(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def rotor_speed_radps(self) -> numpy.ndarray[numpy.float64[4, 1]]:
        """
        rotor speeds, rad/s
        """
    @rotor_speed_radps.setter
    def rotor_speed_radps(self, arg1: numpy.ndarray[numpy.float64[4, 1]]) -> None:
        ...
    @property
    def v(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        velocity, world NED, m/s
        """
    @v.setter
    def v(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
class Rotor:
    """
    One rotor: thrust c_T w^2 along -z_b at the arm tip, drag torque c_Q w^2 about z_b with the sign of spin_direction.
    """
    arm_length_m: float
    speed_max_radps: float
    speed_min_radps: float
    spin_down_time_constant_s: float
    spin_up_time_constant_s: float
    def __copy__(self) -> Rotor:
        ...
    def __deepcopy__(self, memo: dict) -> Rotor:
        ...
    def __init__(self) -> None:
        ...
    @property
    def angle_rad(self) -> float:
        """
        arm direction from x_b towards y_b, rad
        """
    @angle_rad.setter
    def angle_rad(self, arg0: float) -> None:
        ...
    @property
    def c_Q(self) -> float:
        """
        drag coefficient, N m/(rad/s)^2
        """
    @property
    def c_Q_over_c_T_m(self) -> float:
        """
        moment/force ratio, m
        """
    @c_Q_over_c_T_m.setter
    def c_Q_over_c_T_m(self, arg0: float) -> None:
        ...
    @property
    def c_T(self) -> float:
        """
        thrust coefficient, N/(rad/s)^2
        """
    @c_T.setter
    def c_T(self, arg0: float) -> None:
        ...
    @property
    def spin_direction(self) -> int:
        """
        +1 or -1
        """
    @spin_direction.setter
    def spin_direction(self, arg0: int) -> None:
        ...
class Scenario:
    """
    A mission as read from a scenario file. Its values can be read and changed as attributes; parameter checks run when the flight is set up.
    """
    controller: ControllerParams
    duration_s: float
    estimator: EstimatorSettings
    ideal_actuators: bool
    log_rate_hz: float
    mission: Mission
    name: str
    onboard_precision: str
    seed: int
    def __copy__(self) -> Scenario:
        ...
    def __deepcopy__(self, memo: dict) -> Scenario:
        ...
    def __repr__(self) -> str:
        ...
    def run(self, duration_s: float | None = None, progress: typing.Any = None, log_thread: bool = True) -> FlightResult:
        """
        flies the scenario (see geoflight.run)
        """
    @property
    def obstacle_names(self) -> list[str]:
        ...
    @property
    def plant(self) -> QuadrotorParams:
        """
        the vehicle the simulator flies
        """
    @plant.setter
    def plant(self, arg0: QuadrotorParams) -> None:
        ...
    @property
    def resolved_yaml(self) -> str:
        """
        the scenario file that flies this scenario again, as loaded: overrides applied, a generate: section replaced by what it drew (uav_sim --write-scenario); attribute changes made since loading are not in it
        """
    @property
    def simulator(self) -> SimParams:
        """
        the RK4 step and the ground
        """
    @simulator.setter
    def simulator(self, arg0: SimParams) -> None:
        ...
    @property
    def source_file(self) -> str:
        ...
    @property
    def start(self) -> RigidBodyState:
        """
        the initial state
        """
    @start.setter
    def start(self, arg0: RigidBodyState) -> None:
        ...
    @property
    def vehicle(self) -> QuadrotorParams:
        """
        the vehicle the controller is told about
        """
    @vehicle.setter
    def vehicle(self, arg0: QuadrotorParams) -> None:
        ...
    @property
    def vehicle_radius_m(self) -> float:
        """
        collision sphere
        """
    @vehicle_radius_m.setter
    def vehicle_radius_m(self, arg0: float) -> None:
        ...
    @property
    def world_seed(self) -> int | None:
        """
        generate.seed when the file's generate: section drew the world, else None
        """
class ScenarioError(ValueError):
    """
    A bad scenario file, override or set-up: the message is what uav_sim prints after 'uav_sim: ' (file, line, column, key and what was expected). A ValueError.
    """
class SimParams:
    """
    The RK4 plant's settings.
    """
    def __copy__(self) -> SimParams:
        ...
    def __deepcopy__(self, memo: dict) -> SimParams:
        ...
    def __init__(self) -> None:
        ...
    @property
    def dt_s(self) -> float:
        """
        fixed RK4 step, s
        """
    @dt_s.setter
    def dt_s(self, arg0: float) -> None:
        ...
    @property
    def ground_enabled(self) -> bool:
        """
        the plane z = 0
        """
    @ground_enabled.setter
    def ground_enabled(self, arg0: bool) -> None:
        ...
    @property
    def motor_dynamics(self) -> bool:
        """
        first-order rotor lag
        """
    @motor_dynamics.setter
    def motor_dynamics(self, arg0: bool) -> None:
        ...
class SurfacePointSource:
    """
    The authors' obstacle model: obstacles sampled into surface points (world NED, m), each point within eta_0 (+ the vehicle radius) treated as an obstacle of its own in eq. (22).
    """
    def __copy__(self) -> SurfacePointSource:
        ...
    def __deepcopy__(self, memo: dict) -> SurfacePointSource:
        ...
    def __init__(self, points: typing.Any, params: RepulsiveParams = ..., vehicle_radius_m: float = 0.0) -> None:
        """
        points: an (N, 3) array or a list of 3-vectors. Raises ValueError naming the offending field.
        """
    def points(self) -> list[numpy.ndarray[numpy.float64[3, 1]]]:
        """
        the surface points, world NED, m (a list, copied)
        """
class TimedWaypoint:
    """
    A waypoint of a waypoints mission: time (s), position (m, NED), yaw (rad).
    """
    t_s: float
    yaw_rad: float
    def __init__(self, t_s: float, position_m: numpy.ndarray[numpy.float64[3, 1]], yaw_rad: float = 0.0) -> None:
        ...
    @property
    def position_m(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        m, NED
        """
    @position_m.setter
    def position_m(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
class Wrench:
    """
    Total thrust u_T_N (N, along -z_b) and body torque tau_Nm (N m, FRD).
    """
    def __copy__(self) -> Wrench:
        ...
    def __deepcopy__(self, memo: dict) -> Wrench:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, u_T_N: float, tau_Nm: numpy.ndarray[numpy.float64[3, 1]] = ...) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def tau_Nm(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        body frame, N m
        """
    @tau_Nm.setter
    def tau_Nm(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def u_T_N(self) -> float:
        """
        N
        """
    @u_T_N.setter
    def u_T_N(self, arg0: float) -> None:
        ...
class WrenchEstimator:
    """
    r-order momentum-based estimator of the external wrench w_e = [f_e (world NED, N); tau_e (body FRD, N m)], eqs. (23)-(26), on the momentum q = [m v; I_b omega]; w_hat = G(s) w_e with a Butterworth (or given) G. Accessors return copies.
    """
    @staticmethod
    def check(params: WrenchEstimatorParams) -> typing.Any:
        """
        None when the estimator can be built, else the first offending field
        """
    def __copy__(self) -> WrenchEstimator:
        ...
    def __deepcopy__(self, memo: dict) -> WrenchEstimator:
        ...
    def __init__(self, params: WrenchEstimatorParams) -> None:
        """
        Raises ValueError (naming the field) when the parameters fail their check.
        """
    def force_world_N(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        f_e_hat, world NED, N (a copy)
        """
    def gains(self) -> list[float[8]]:
        """
        K_1..K_r (1/s) as computed at construction, 8 values (a copy)
        """
    def gamma(self, i: int) -> numpy.ndarray[numpy.float64[6, 1]]:
        """
        gamma_i, i = 1..r: the internal states of eq. (23), unit of a wrench (a copy)
        """
    def order(self) -> int:
        """
        r
        """
    def params(self) -> WrenchEstimatorParams:
        """
        the parameters (a copy)
        """
    def rejected_samples(self) -> int:
        """
        samples rejected since construction (input or result)
        """
    @typing.overload
    def reset(self, v_world_mps: numpy.ndarray[numpy.float64[3, 1]], omega_body_radps: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        """
        start from a measured state: q(0) = [m v; I_b omega] (v world NED m/s, omega body rad/s), estimate zero; the attitude of this instant is taken from the next sample
        """
    @typing.overload
    def reset(self, v_world_mps: numpy.ndarray[numpy.float64[3, 1]], omega_body_radps: numpy.ndarray[numpy.float64[3, 1]], R_body_to_world: numpy.ndarray[numpy.float64[3, 3]]) -> None:
        """
        as above, with the attitude R (body FRD to world NED) at that instant too
        """
    def status(self) -> EstimatorStatus:
        """
        EstimatorStatus of the last sample
        """
    def step(self, input: WrenchEstimatorInput, dt_s: float) -> numpy.ndarray[numpy.float64[6, 1]]:
        """
        update, then return wrench() (a copy)
        """
    def torque_body_Nm(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        tau_e_hat, body FRD, N m (a copy)
        """
    def update(self, input: WrenchEstimatorInput, dt_s: float) -> None:
        """
        One step of length dt_s (s) on a WrenchEstimatorInput. A rejected sample keeps the previous estimate (status() says why) and the next valid one re-anchors; a new dt_s re-discretises.
        """
    def wrench(self) -> numpy.ndarray[numpy.float64[6, 1]]:
        """
        w_hat = gamma_r = [f_e_hat (world NED, N); tau_e_hat (body FRD, N m)], 6 values (a copy)
        """
class WrenchEstimatorInput:
    """
    One estimator sample: the measured state at the end of the step and the command held over it.
    """
    @staticmethod
    def from_state(x: RigidBodyState, command: Wrench) -> WrenchEstimatorInput:
        """
        The sample of a state x (RigidBodyState: its v, omega and R) and the command held over the step that ended there (a Wrench, e.g. AllocationResult.achieved or Allocator.wrench_from_speeds of the rotor speeds), in one call
        """
    def __copy__(self) -> WrenchEstimatorInput:
        ...
    def __deepcopy__(self, memo: dict) -> WrenchEstimatorInput:
        ...
    @typing.overload
    def __init__(self) -> None:
        """
        at rest, R = identity, zero command
        
        2. __init__(self: geoflight._geoflight.WrenchEstimatorInput, velocity_world_mps: numpy.ndarray[numpy.float64[3, 1]] = array([0., 0., 0.]), omega_body_radps: numpy.ndarray[numpy.float64[3, 1]] = array([0., 0., 0.]), R_body_to_world: numpy.ndarray[numpy.float64[3, 3]] = array([[1., 0., 0.],
               [0., 1., 0.],
               [0., 0., 1.]]), thrust_N: float = 0.0, torque_body_Nm: numpy.ndarray[numpy.float64[3, 1]] = array([0., 0., 0.])) -> None
        
        a sample from its fields
        """
    @property
    def R_body_to_world(self) -> numpy.ndarray[numpy.float64[3, 3]]:
        """
        R: body FRD to world NED
        """
    @R_body_to_world.setter
    def R_body_to_world(self, arg1: numpy.ndarray[numpy.float64[3, 3]]) -> None:
        ...
    @property
    def omega_body_radps(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        omega, body FRD, rad/s
        """
    @omega_body_radps.setter
    def omega_body_radps(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def thrust_N(self) -> float:
        """
        u_T (N, along -z_b) held over the step that ends at this sample (zero-order hold)
        """
    @thrust_N.setter
    def thrust_N(self, arg0: float) -> None:
        ...
    @property
    def torque_body_Nm(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        tau (N m, body FRD) held over the step that ends at this sample
        """
    @torque_body_Nm.setter
    def torque_body_Nm(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
    @property
    def velocity_world_mps(self) -> numpy.ndarray[numpy.float64[3, 1]]:
        """
        v, world NED, m/s
        """
    @velocity_world_mps.setter
    def velocity_world_mps(self, arg1: numpy.ndarray[numpy.float64[3, 1]]) -> None:
        ...
class WrenchEstimatorParams:
    """
    Configuration of the r-order momentum-based wrench estimator (eqs. 23-26), checked once when the estimator is built.
    """
    def __copy__(self) -> WrenchEstimatorParams:
        ...
    def __deepcopy__(self, memo: dict) -> WrenchEstimatorParams:
        ...
    def __init__(self) -> None:
        """
        mass_kg 0 and inertia 0 (to be set), g 9.81, order 1, no cut-off or gains
        """
    def check(self) -> typing.Any:
        """
        None when valid, else the first offending field and what was expected
        """
    def validate(self) -> None:
        """
        raises ValueError naming the first offending field
        """
    @property
    def cutoff_radps(self) -> float:
        """
        > 0: Butterworth gains of this cut-off (rad/s, eqs. 25-26); 0: use `gains` instead
        """
    @cutoff_radps.setter
    def cutoff_radps(self, arg0: float) -> None:
        ...
    @property
    def gains(self) -> list[float[8]]:
        """
        explicit K_1..K_r (1/s), used only when cutoff_radps == 0; set from up to 8 values (the rest zero), read as a list of 8 (a copy)
        """
    @gains.setter
    def gains(self, arg1: list[float]) -> None:
        ...
    @property
    def gravity_mps2(self) -> float:
        """
        g, m/s^2, along +z (NED)
        """
    @gravity_mps2.setter
    def gravity_mps2(self, arg0: float) -> None:
        ...
    @property
    def inertia_kgm2(self) -> numpy.ndarray[numpy.float64[3, 3]]:
        """
        I_b, 3x3, body frame (FRD), kg m^2
        """
    @inertia_kgm2.setter
    def inertia_kgm2(self, arg1: numpy.ndarray[numpy.float64[3, 3]]) -> None:
        ...
    @property
    def mass_kg(self) -> float:
        """
        nominal mass m, kg
        """
    @mass_kg.setter
    def mass_kg(self, arg0: float) -> None:
        ...
    @property
    def nominal_dt_s(self) -> float:
        """
        sample time (s) to discretise for at construction; 0 = on the first step
        """
    @nominal_dt_s.setter
    def nominal_dt_s(self, arg0: float) -> None:
        ...
    @property
    def order(self) -> int:
        """
        r, 1..kMaxEstimatorOrder
        """
    @order.setter
    def order(self, arg0: int) -> None:
        ...
def accepted_keys() -> list[str]:
    """
    every scenario key path read so far in this process
    """
def ardrone() -> QuadrotorParams:
    """
    the paper's ArDrone, X layout (REFERENCE.md section 1)
    """
def attractive_force(q: numpy.ndarray[numpy.float64[3, 1]], q_goal: numpy.ndarray[numpy.float64[3, 1]], params: AttractiveParams = ...) -> numpy.ndarray[numpy.float64[3, 1]]:
    """
    Eq. (18): f_a = k_a e for |e| < d (eq. 15), f_b = k_a d e/|e| for |e| >= d (eq. 17), e = q_goal - q (world NED, m)
    """
def attractive_potential(q: numpy.ndarray[numpy.float64[3, 1]], q_goal: numpy.ndarray[numpy.float64[3, 1]], params: AttractiveParams = ...) -> float:
    """
    The potential whose negative gradient is eq. (18): eq. (14) inside the switch distance d, d * eq. (16) minus a constant outside (continuous and C^1 at |e| = d)
    """
def attractive_potential_conic(q: numpy.ndarray[numpy.float64[3, 1]], q_goal: numpy.ndarray[numpy.float64[3, 1]], k_a: float) -> float:
    """
    U_b = k_a |e|, eq. (16), e = q_goal - q (world NED, m)
    """
def attractive_potential_quadratic(q: numpy.ndarray[numpy.float64[3, 1]], q_goal: numpy.ndarray[numpy.float64[3, 1]], k_a: float) -> float:
    """
    U_a = 1/2 k_a |e|^2, eq. (14), e = q_goal - q (world NED, m)
    """
def butterworth_coefficients(order: int, cutoff_radps: float) -> list[float[8]]:
    """
    Denominator coefficients c_0..c_{r-1} of the order-r Butterworth low-pass of cut-off omega_c (rad/s), eq. (26) (c_r = 1 implied; c_0 = omega_c^r): kMaxEstimatorOrder values, zero beyond r-1.
    """
def butterworth_gains(order: int, cutoff_radps: float) -> list[float[8]]:
    """
    Gains K_1..K_r (1/s) of an order-r Butterworth estimator of cut-off omega_c (rad/s), eqs. (25)-(26): a list of kMaxEstimatorOrder values, K_i at index i-1, zero beyond r. ValueError (naming order or cutoff_radps) for an order outside [1, 8] or a cut-off that is not finite and > 0.
    """
def coefficients_from_gains(order: int, gains: list[float]) -> list[float[8]]:
    """
    c_j = prod_{i=j+1..r} K_i, eq. (25); gains K_1..K_r (1/s)
    """
def data_directory() -> str:
    """
    where bare scenario names are looked up
    """
def discretise_cylinder_surface(x_m: float, y_m: float, radius_m: float, height_m: float, n_angles: int, n_heights: int, base_z_m: float = 0.0) -> list[numpy.ndarray[numpy.float64[3, 1]]]:
    """
    Surface points of a vertical cylinder at (x, y) with its top at z = base_z - height (NED): n_angles around x n_heights from base to top. ValueError unless n_angles >= 1 and n_heights >= 2.
    """
def gains_from_coefficients(order: int, coefficients: list[float]) -> list[float[8]]:
    """
    inverse of eq. (25): K_r = c_{r-1}, K_j = c_{j-1} / c_j; ValueError unless every c_j is finite and > 0
    """
def is_hurwitz(order: int, coefficients: list[float]) -> bool:
    """
    Routh-Hurwitz test of s^r + c_{r-1} s^{r-1} + ... + c_0: True iff every root has a negative real part
    """
def load_scenario(path: str, overrides: typing.Any = None) -> Scenario:
    """
    Reads a scenario file (or a bare name from the data directory) with overrides {key.path: value}, the keys and checks of uav_sim --set. Raises ScenarioError naming the file, line, column and key.
    """
def parse_scenario(text: str, label: str = '<string>', overrides: typing.Any = None) -> Scenario:
    """
    Reads scenario text; `label` stands for the file name in messages.
    """
def plus_layout(base: QuadrotorParams = ...) -> QuadrotorParams:
    """
    the '+' layout of eq. (4) with the base's body and rotor coefficients
    """
def repulsive_force(q: numpy.ndarray[numpy.float64[3, 1]], obstacle: ObstacleInfluence, eta_min_m: float = 0.05) -> numpy.ndarray[numpy.float64[3, 1]]:
    """
    f_r_i = -grad U_r_i, eq. (20), for a vehicle at q (world NED, m): pushes away from the obstacle's nearest point (towards the outside when inside); zero on the surface itself
    """
def repulsive_magnitude(eta_m: float, params: RepulsiveParams = ..., eta_min_m: float = 0.05) -> float:
    """
    |f_r_i| = k_r / eta^2 (1/eta - 1/eta_0)^(gamma-1), eq. (20), with eta clamped from below at eta_min_m (m); zero beyond eta_0
    """
def repulsive_potential(eta_m: float, params: RepulsiveParams = ...) -> float:
    """
    U_r_i, eq. (19), at clearance eta_m (m); zero beyond eta_0, +inf at eta <= 0 (not clamped)
    """
def run(scenario: Scenario, duration_s: float | None = None, progress: typing.Any = None, log_thread: bool = True) -> FlightResult:
    """
    Flies a scenario and returns its FlightResult. The GIL is released while it flies (threads run flights in parallel). progress: None, True (a bar on sys.stderr) or a callable taking the fraction done. Ctrl-C abandons the flight with KeyboardInterrupt. log_thread: format log.csv on a second thread (the same text); pass False when other flights keep every core busy, where the extra thread only competes with them.
    """
@typing.overload
def total_force(q: numpy.ndarray[numpy.float64[3, 1]], q_goal: numpy.ndarray[numpy.float64[3, 1]], params: ApfParams, obstacles: list[ObstacleInfluence] = []) -> ApfForce:
    """
    F_total = f_a + sum_i f_r_i, eq. (22), over the given obstacles in range (world NED) -> ApfForce
    """
@typing.overload
def total_force(q: numpy.ndarray[numpy.float64[3, 1]], q_goal: numpy.ndarray[numpy.float64[3, 1]], params: ApfParams, source: SurfacePointSource) -> ApfForce:
    """
    F_total, eq. (22), with every surface point of `source` within reach as an obstacle -> ApfForce
    """
kDefaultEtaMin_m: float = 0.05
kMaxEstimatorOrder: int = 8
kStatusHeadingSingular: int = 4
kStatusNonfiniteReference: int = 2
kStatusNonfiniteState: int = 1
kStatusOk: int = 0
kStatusPositionErrorSaturated: int = 32
kStatusThrustClamped: int = 8
kStatusTiltLimited: int = 16
kStatusVelocityErrorSaturated: int = 64
