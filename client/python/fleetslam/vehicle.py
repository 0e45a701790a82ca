"""Vehicle descriptions from YAML (config/vehicles/*.yaml) or a dict of the same shape, as API
messages.

The keys are those of ``fleetslam register --vehicle FILE`` (core/config/vehicle_config.h):
vehicle_id, map_id, fleet_id, gnss_antenna_vehicle_m [x, y, z], radars (sensor_id, model,
T_vehicle_sensor {x_m, y_m, z_m, yaw_rad}, azimuth_fov_rad, elevation_fov_rad, min_range_m,
max_range_m, cycle_time_s, range_rms_m, azimuth_rms_rad, range_rate_rms_mps). Unknown keys are
errors, as in the C++ reader; the values' ranges are checked by the server (INVALID_ARGUMENT naming
the field).
"""

from __future__ import annotations

import math
import os
from typing import Any, Mapping, Optional, Sequence, Union

from fleetslam.v1 import geometry_pb2, service_pb2, vehicle_pb2

DEFAULT_FLEET_ID = "default"

RADAR_MODELS = {
    "generic_range": vehicle_pb2.RADAR_MODEL_GENERIC_RANGE,
    "continental_ars408": vehicle_pb2.RADAR_MODEL_CONTINENTAL_ARS408,
    "delphi_srr": vehicle_pb2.RADAR_MODEL_DELPHI_SRR,
    "generic_radar": vehicle_pb2.RADAR_MODEL_GENERIC_RADAR,
}
_TOP_KEYS = ("vehicle_id", "map_id", "fleet_id", "gnss_antenna_vehicle_m", "radars")
_POSE_KEYS = ("x_m", "y_m", "z_m", "yaw_rad")
_MOUNT_NUMBERS = (
    "azimuth_fov_rad",
    "elevation_fov_rad",
    "min_range_m",
    "max_range_m",
    "cycle_time_s",
    "range_rms_m",
    "azimuth_rms_rad",
    "range_rate_rms_mps",
)
_MOUNT_KEYS = ("sensor_id", "model", "T_vehicle_sensor") + _MOUNT_NUMBERS

VehicleSpec = Union[
    str,
    "os.PathLike[str]",
    Mapping[str, Any],
    vehicle_pb2.Vehicle,
    service_pb2.RegisterVehicleRequest,
]


def _check_keys(section: Mapping[str, Any], known: Sequence[str], where: str) -> None:
    if not isinstance(section, Mapping):
        raise ValueError(f"{where}: expected a mapping, got {type(section).__name__}")
    for key in section:
        if key not in known:
            raise ValueError(f"{where}: unknown key \"{key}\" (known: {', '.join(known)})")


def _as_float(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{where}: expected a number, got {value!r}")
    return float(value)


def _number(section: Mapping[str, Any], key: str, where: str) -> float:
    return _as_float(section.get(key, 0.0), f"{where}.{key}")


def _string(section: Mapping[str, Any], key: str, where: str) -> str:
    value = section.get(key, "")
    if not isinstance(value, str):
        raise ValueError(f"{where}.{key}: expected a string, got {value!r}")
    return value


def vehicle_from_dict(spec: Mapping[str, Any], where: str = "vehicle") -> vehicle_pb2.Vehicle:
    """The Vehicle message of a dict shaped like config/vehicles/*.yaml (ValueError if bad)."""
    _check_keys(spec, _TOP_KEYS, where)
    vehicle = vehicle_pb2.Vehicle(
        vehicle_id=_string(spec, "vehicle_id", where),
        map_id=_string(spec, "map_id", where),
        fleet_id=_string(spec, "fleet_id", where) or DEFAULT_FLEET_ID,
    )
    antenna = spec.get("gnss_antenna_vehicle_m")
    if antenna is not None:
        if not isinstance(antenna, Sequence) or isinstance(antenna, str) or len(antenna) != 3:
            raise ValueError(f"{where}.gnss_antenna_vehicle_m: expected [x, y, z]")
        xyz = [_as_float(v, f"{where}.gnss_antenna_vehicle_m[{i}]") for i, v in enumerate(antenna)]
        vehicle.rig.gnss_antenna_vehicle_m.CopyFrom(
            geometry_pb2.Vector3(x=xyz[0], y=xyz[1], z=xyz[2])
        )
    radars = spec.get("radars", [])
    if not isinstance(radars, Sequence) or isinstance(radars, str):
        raise ValueError(f"{where}.radars: expected a list")
    for i, mount in enumerate(radars):
        at = f"{where}.radars[{i}]"
        _check_keys(mount, _MOUNT_KEYS, at)
        model = _string(mount, "model", at)
        if model not in RADAR_MODELS:
            raise ValueError(f"{at}.model: \"{model}\" is not one of {', '.join(RADAR_MODELS)}")
        radar = vehicle.rig.radars.add(
            sensor_id=_string(mount, "sensor_id", at), model=RADAR_MODELS[model]
        )
        pose = mount.get("T_vehicle_sensor", {})
        _check_keys(pose, _POSE_KEYS, f"{at}.T_vehicle_sensor")
        x, y, z, yaw = (_number(pose, k, f"{at}.T_vehicle_sensor") for k in _POSE_KEYS)
        radar.T_vehicle_sensor.translation_m.CopyFrom(geometry_pb2.Vector3(x=x, y=y, z=z))
        # A rotation about +z by yaw: the unit quaternion (cos(yaw/2), 0, 0, sin(yaw/2)).
        radar.T_vehicle_sensor.rotation.CopyFrom(
            geometry_pb2.Quaternion(w=math.cos(yaw / 2), z=math.sin(yaw / 2))
        )
        for key in _MOUNT_NUMBERS:
            setattr(radar, key, _number(mount, key, at))
    return vehicle


def load_vehicle_yaml(path: Union[str, "os.PathLike[str]"]) -> vehicle_pb2.Vehicle:
    """The Vehicle message of a YAML file (needs PyYAML, Debian's python3-yaml)."""
    import yaml  # only needed for files

    path = os.fspath(path)
    with open(path, encoding="utf-8") as f:
        try:
            spec = yaml.safe_load(f)
        except yaml.YAMLError as e:
            raise ValueError(f"{path}: YAML syntax error: {e}") from None
    return vehicle_from_dict(spec if spec is not None else {}, where=path)


def registration_request(
    vehicle: VehicleSpec, map_origin: Optional[Sequence[float]] = None
) -> service_pb2.RegisterVehicleRequest:
    """A RegisterVehicleRequest from a YAML path, a dict, a Vehicle or a RegisterVehicleRequest.

    ``map_origin`` = (latitude_deg, longitude_deg[, altitude_m]): the world frame's origin when
    this registration creates the map (otherwise the map keeps its own).
    """
    if isinstance(vehicle, service_pb2.RegisterVehicleRequest):
        request = service_pb2.RegisterVehicleRequest()
        request.CopyFrom(vehicle)
    else:
        request = service_pb2.RegisterVehicleRequest()
        if isinstance(vehicle, vehicle_pb2.Vehicle):
            request.vehicle.CopyFrom(vehicle)
        elif isinstance(vehicle, Mapping):
            request.vehicle.CopyFrom(vehicle_from_dict(vehicle))
        elif isinstance(vehicle, (str, os.PathLike)):
            request.vehicle.CopyFrom(load_vehicle_yaml(vehicle))
        else:
            raise TypeError(
                f"cannot register a {type(vehicle).__name__}: give a YAML path, a dict, "
                "a Vehicle or a RegisterVehicleRequest"
            )
    if map_origin is not None:
        values = list(map_origin) + [0.0] * (3 - len(map_origin))
        request.map_origin.CopyFrom(
            geometry_pb2.GeodeticPoint(
                latitude_deg=values[0], longitude_deg=values[1], altitude_m=values[2]
            )
        )
    return request
