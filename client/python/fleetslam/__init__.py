"""Python client of the fleetslam radar SLAM service (gRPC API fleetslam.v1; docs/clients.md).

>>> from fleetslam import FleetClient
>>> with FleetClient("127.0.0.1:50051") as client:
...     client.register("config/vehicles/demo-car.yaml")
...     trajectory = client.trajectory("demo-car")   # stamp_ns (N,), poses (N, 3)
"""

from fleetslam.client import FleetClient
from fleetslam.errors import FleetSlamError
from fleetslam.logfile import Log, LogFormatError, read_log
from fleetslam.results import (
    CollisionWarning,
    IngestReport,
    LeftOutVehicle,
    MapStatus,
    MergedObject,
    MergedView,
    OccupancyMap,
    Pose,
    Pose2D,
    RegisterResult,
    Rejection,
    RoadBoundaries,
    RoadBoundary,
    ServerStatus,
    Trajectory,
    VehicleInfo,
    VehicleStatus,
)

__version__ = "0.1.0"

__all__ = [
    "CollisionWarning",
    "FleetClient",
    "FleetSlamError",
    "IngestReport",
    "LeftOutVehicle",
    "Log",
    "LogFormatError",
    "MapStatus",
    "MergedObject",
    "MergedView",
    "OccupancyMap",
    "Pose",
    "Pose2D",
    "RegisterResult",
    "Rejection",
    "RoadBoundaries",
    "RoadBoundary",
    "ServerStatus",
    "Trajectory",
    "VehicleInfo",
    "VehicleStatus",
    "read_log",
]
