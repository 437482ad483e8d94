"""The one table of system and port names. Builders name every system from here, and code that looks a
system or a port up by name (the compiled paths, the analysis) reads the same constants. ``registered``
looks a variant's builder up in its registry."""

from __future__ import annotations

__all__ = ["Port", "System", "logger_name", "registered"]


class System:
    """Names of the systems in a built Diagram (a wheeled plant is named by its robot model)."""

    SOURCE_SENSOR = "source_sensor"
    SOURCE_TRAJECTORY = "source_trajectory"
    NAVIGATION_FUNCTION = "navigation_function"
    LOG_BARRIER = "log_barrier"
    HIGH_PASS_FILTER = "high_pass_filter"
    DEMODULATOR_INTEGRATOR = "demodulator_integrator"
    PARTICLE = "particle"
    TRACKING_CONTROLLER = "tracking_controller"
    BASE_COMMAND = "base_command"
    QUADROTOR_POSITION = "quadrotor_position"
    OBSTACLE_DETECTOR = "obstacle_detector"
    COLLISION_MONITOR = "collision_monitor"
    MEASUREMENT_NOISE = "measurement_noise"
    NOISE_GAIN = "noise_std"
    NOISY_F0 = "noisy_f0"
    SENSOR_MODEL = "sensor_model_"  # + the model's index in source.sensor and its type: "sensor_model_0_SampleHold"
    AVERAGED_PREFIX = "averaged_"
    AVERAGED_MODEL = "model"  # under AVERAGED_PREFIX: "averaged_model"


class Port:
    """Names of the ports the builders connect and export."""

    Q = "q"
    POSE = "pose"
    WHEEL_SPEEDS = "wheel_speeds"
    ATTITUDE = "attitude"
    VELOCITY = "velocity"
    TWIST = "twist"
    F0 = "f0"
    SOURCE_POSITION = "source_position"
    NOISE = "noise"
    Y_MEASURED = "y_measured"
    Y_OUT = "y_out"
    P_S = "p_s"
    GRAD_F0 = "grad_f0"
    OBSTACLE_MAP = "obstacle_map"
    PHI = "phi"
    GRAD_PHI = "grad_phi"
    Y = "y"
    OFFSET = "offset"
    PSI = "psi"
    GRAD_PSI = "grad_psi"
    E = "e"
    P_HAT = "p_hat"
    REFERENCE = "reference"
    REFERENCE_VELOCITY = "reference_velocity"
    P_AV = "p_av"
    STATE = "state"
    THRUSTS = "thrusts"


def registered(table: dict, spec, what: str):
    """The entry of ``table`` (a registry by type) for ``spec``; TypeError naming ``what`` and the registered
    types for an unregistered one."""
    try:
        return table[type(spec)]
    except KeyError:
        raise TypeError(f"no {what} {spec!r}; registered: " + ", ".join(t.__name__ for t in table)) from None


def logger_name(signal: str, prefix: str = "") -> str:
    """The name of the VectorLogSink that logs ``signal``."""
    return f"{prefix}{signal}_logger"
