"""Plain answers of the queries: dataclasses with numpy arrays, each built from its API message
once.

Units and frames are those of the proto fields they come from (proto/fleetslam/v1/*.proto): metres,
radians, nanoseconds since the Unix epoch; world frame = the map's local ENU frame. Enum values are
their proto names without the type's prefix (``"OPTIMIZED"`` for ``POSE_SOURCE_OPTIMIZED``). Where
a dataclass keeps only the main fields, ``proto`` holds the whole message (every status counter,
for instance).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, List, Optional, Tuple

import grpc
import numpy as np

from fleetslam.errors import status_code_from_int
from fleetslam.v1 import geometry_pb2, map_pb2, service_pb2, vehicle_pb2

UNKNOWN_CELL = 255  # OccupancyGrid.cells: never observed


def _enum_name(enum_type: Any, value: int, prefix: str) -> str:
    try:
        name = enum_type.Name(value)
    except ValueError:
        return str(value)
    return name[len(prefix) :] if name.startswith(prefix) else name


def _proto_field() -> Any:
    return field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: rotation by yaw_rad about +z, then translation (geometry.proto Pose2D)."""

    x_m: float
    y_m: float
    yaw_rad: float

    @classmethod
    def from_proto(cls, p: geometry_pb2.Pose2D) -> Pose2D:
        return cls(p.x_m, p.y_m, p.yaw_rad)


@dataclass
class RegisterResult:
    created: bool  # False when the vehicle already existed with this description
    last_accepted_seq: int  # where its data resumes (0 for a new vehicle)


@dataclass
class Rejection:
    """A sensor message the server did not accept (not retried: the stream goes on)."""

    seq: int
    code: grpc.StatusCode
    message: str  # names the offending field

    @classmethod
    def from_proto(cls, r: service_pb2.Rejection) -> Rejection:
        return cls(r.seq, status_code_from_int(r.code), r.message)


@dataclass
class IngestReport:
    """What one ``FleetClient.ingest`` did, and what the server acknowledged."""

    vehicle_id: str
    sent: int = 0  # messages written to the stream (over every attempt)
    skipped_already_accepted: int = (
        0  # messages at or below the server's last accepted seq, not sent again
    )
    last_accepted_seq: int = 0
    last_processed_seq: int = 0
    last_stored_seq: int = 0  # durable on the server (IngestAck.last_stored_seq)
    durable: bool = False  # the server logs what it accepts
    duplicates: int = 0  # messages the server ignored as already accepted
    reconnects: int = 0
    rejections: List[Rejection] = field(default_factory=list)

    @property
    def acknowledged_seq(self) -> int:
        """The last stored seq when the server is durable, else the last accepted one."""
        return self.last_stored_seq if self.durable else self.last_accepted_seq


@dataclass
class Pose:
    stamp_ns: int
    T_world_vehicle: Pose2D
    covariance: Optional[np.ndarray]  # 3 x 3 of (x_m, y_m, yaw_rad); None when unknown
    source: str  # "DEAD_RECKONING", "EKF" or "OPTIMIZED"
    last_processed_seq: int

    @classmethod
    def from_proto(cls, r: service_pb2.GetPoseResponse) -> Pose:
        values = list(r.covariance.values)
        covariance = np.array(values, dtype=np.float64).reshape(3, 3) if len(values) == 9 else None
        return cls(
            r.stamp_ns,
            Pose2D.from_proto(r.T_world_vehicle),
            covariance,
            _enum_name(service_pb2.PoseSource, r.source, "POSE_SOURCE_"),
            r.last_processed_seq,
        )


@dataclass
class Trajectory:
    """One node per processed radar cycle, in the map's world frame."""

    vehicle_id: str
    stamp_ns: np.ndarray  # (N,) int64
    poses: np.ndarray  # (N, 3) float64: x_m, y_m, yaw_rad
    source: str

    def __len__(self) -> int:
        return int(self.stamp_ns.shape[0])

    def as_array(self) -> np.ndarray:
        """(N, 4) float64: stamp in seconds, x_m, y_m, yaw_rad."""
        return np.column_stack([self.stamp_ns.astype(np.float64) * 1e-9, self.poses])

    @classmethod
    def from_proto(cls, vehicle_id: str, r: service_pb2.GetTrajectoryResponse) -> Trajectory:
        n = len(r.nodes)
        stamps = np.fromiter((node.stamp_ns for node in r.nodes), dtype=np.int64, count=n)
        poses = np.array(
            [
                (node.T_world_vehicle.x_m, node.T_world_vehicle.y_m, node.T_world_vehicle.yaw_rad)
                for node in r.nodes
            ],
            dtype=np.float64,
        ).reshape(n, 3)
        return cls(
            vehicle_id, stamps, poses, _enum_name(service_pb2.PoseSource, r.source, "POSE_SOURCE_")
        )


@dataclass
class OccupancyMap:
    """A piece of an occupancy grid, axis-aligned with its frame (map.proto OccupancyGrid).

    ``cells[row, col]``: row 0 at ``origin_y_m`` (the bottom, as in ROS), column 0 at
    ``origin_x_m``; 0..100 = probability of occupancy in percent, 255 = unknown. For matplotlib:
    ``imshow(m.cells, origin="lower", extent=m.extent)``.
    """

    cells: np.ndarray  # (height, width) uint8
    resolution_m: float
    origin_x_m: float  # lower-left corner of cell (0, 0)
    origin_y_m: float

    @property
    def width(self) -> int:
        return int(self.cells.shape[1])

    @property
    def height(self) -> int:
        return int(self.cells.shape[0])

    @property
    def extent(self) -> Tuple[float, float, float, float]:
        """(min_x, max_x, min_y, max_y) of the cells' edges, metres."""
        return (
            self.origin_x_m,
            self.origin_x_m + self.width * self.resolution_m,
            self.origin_y_m,
            self.origin_y_m + self.height * self.resolution_m,
        )

    def occupancy(self) -> np.ndarray:
        """Probability of occupancy in [0, 1] per cell, NaN where unknown."""
        p = self.cells.astype(np.float64) / 100.0
        p[self.cells == UNKNOWN_CELL] = np.nan
        return p

    @classmethod
    def from_proto(cls, g: map_pb2.OccupancyGrid) -> OccupancyMap:
        cells = np.frombuffer(g.cells, dtype=np.uint8)
        if cells.size != g.width * g.height:  # an image answer (PNG / PGM) carries no cells
            cells = np.full(g.width * g.height, UNKNOWN_CELL, dtype=np.uint8)
        return cls(
            cells.reshape(g.height, g.width).copy(), g.resolution_m, g.origin_x_m, g.origin_y_m
        )


@dataclass
class RoadBoundary:
    """A road boundary polyline in the world frame (map.proto RoadBoundary)."""

    track_id: int
    side: str  # "LEFT", "RIGHT", or "UNSPECIFIED" for a map's fused lines
    points: np.ndarray  # (N, 3): x_m, y_m, yaw_rad (the local direction of the line)
    segment_confidence: np.ndarray  # (N - 1,) in [0, 1]
    lateral_distance_m: float
    mass_boundary: float
    mass_not_boundary: float
    mass_unknown: float
    vertex_observations: np.ndarray  # (N,) for map queries, empty for vehicle queries
    vehicle_ids: List[str]
    measured: bool

    @classmethod
    def from_proto(cls, b: map_pb2.RoadBoundary) -> RoadBoundary:
        points = np.array([(p.x_m, p.y_m, p.yaw_rad) for p in b.points], dtype=np.float64).reshape(
            -1, 3
        )
        return cls(
            b.track_id,
            _enum_name(map_pb2.BoundarySide, b.side, "BOUNDARY_SIDE_"),
            points,
            np.array(b.segment_confidence, dtype=np.float64),
            b.lateral_distance_m,
            b.mass_boundary,
            b.mass_not_boundary,
            b.mass_unknown,
            np.array(b.vertex_observations, dtype=np.int64),
            list(b.vehicle_ids),
            b.measured,
        )


@dataclass
class RoadBoundaries:
    boundaries: List[RoadBoundary]
    stamp_ns: int  # vehicle queries: the boundary frame's time; 0 for map queries
    T_world_vehicle: Optional[
        Pose2D
    ]  # vehicle queries: the vehicle's pose then; None for map queries

    @classmethod
    def from_proto(cls, r: service_pb2.GetRoadBoundariesResponse) -> RoadBoundaries:
        pose = Pose2D.from_proto(r.T_world_vehicle) if r.HasField("T_world_vehicle") else None
        return cls([RoadBoundary.from_proto(b) for b in r.boundaries], r.stamp_ns, pose)


@dataclass
class VehicleInfo:
    vehicle_id: str
    fleet_id: str
    map_id: str
    mode: str  # "MAPPING" or "LOCALIZATION" ("UNSPECIFIED" is read as mapping)
    radar_ids: List[str]
    point_cloud_ids: List[str]
    proto: Any = _proto_field()  # vehicle_pb2.Vehicle with the whole rig

    @classmethod
    def from_proto(cls, v: vehicle_pb2.Vehicle) -> VehicleInfo:
        return cls(
            v.vehicle_id,
            v.fleet_id,
            v.map_id,
            _enum_name(vehicle_pb2.SessionMode, v.mode, "SESSION_MODE_"),
            [r.sensor_id for r in v.rig.radars],
            [c.sensor_id for c in v.rig.point_clouds],
            v,
        )


@dataclass
class VehicleStatus:
    vehicle_id: str
    map_id: str
    finished: bool
    streaming: bool
    optimized: bool
    messages_accepted: int
    messages_rejected: int
    messages_processed: int
    scans_processed: int
    last_accepted_seq: int
    last_processed_seq: int
    queue_depth: int
    distance_travelled_m: float
    world_alignment: str
    proto: Any = (
        _proto_field()
    )  # service_pb2.VehicleStatus: every counter (front end, pose graph, merge, ...)

    @classmethod
    def from_proto(cls, v: service_pb2.VehicleStatus) -> VehicleStatus:
        return cls(
            v.vehicle_id,
            v.map_id,
            v.finished,
            v.streaming,
            v.optimized,
            v.messages_accepted,
            v.messages_rejected,
            v.messages_processed,
            v.scans_processed,
            v.last_accepted_seq,
            v.last_processed_seq,
            v.queue_depth,
            v.distance_travelled_m,
            v.world_alignment,
            v,
        )


@dataclass
class MapStatus:
    map_id: str
    resolution_m: float
    tiles: int
    memory_bytes: int
    extent: Optional[
        Tuple[float, float, float, float]
    ]  # (min_x, min_y, max_x, max_y); None when empty
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, m: service_pb2.MapStatus) -> MapStatus:
        e = m.extent
        extent = (e.min_x_m, e.min_y_m, e.max_x_m, e.max_y_m) if m.HasField("extent") else None
        return cls(m.map_id, m.resolution_m, m.tiles, m.memory_bytes, extent, m)


@dataclass
class ServerStatus:
    serving: bool
    version: str
    uptime_s: float
    worker_threads: int
    durability: str  # "log" or "none"
    vehicles: List[VehicleStatus]
    maps: List[MapStatus]
    proto: Any = _proto_field()

    def vehicle(self, vehicle_id: str) -> VehicleStatus:
        """The status of one vehicle (KeyError when the server does not know it)."""
        for v in self.vehicles:
            if v.vehicle_id == vehicle_id:
                return v
        raise KeyError(vehicle_id)

    @classmethod
    def from_proto(cls, r: service_pb2.GetStatusResponse) -> ServerStatus:
        return cls(
            r.serving,
            r.version,
            r.uptime_s,
            r.worker_threads,
            r.durability.mode,
            [VehicleStatus.from_proto(v) for v in r.vehicles],
            [MapStatus.from_proto(m) for m in r.maps],
            r,
        )


@dataclass
class MergedObject:
    """An object of a merged view, in the ego's frame at the view's stamp (map.proto)."""

    source_vehicle_id: str
    object_id: int
    is_vehicle: bool
    T_ego_object: Pose2D
    velocity_mps: Tuple[float, float]  # over ground, ego axes
    length_m: float
    width_m: float
    age_s: float
    seen_by_ego: bool
    also_seen_by: List[str]
    covariance: Optional[np.ndarray]  # 4 x 4 of (x_m, y_m, vx_mps, vy_mps); None when absent

    @classmethod
    def from_proto(cls, o: map_pb2.MergedObject) -> MergedObject:
        cov = (
            np.array(o.covariance, dtype=np.float64).reshape(4, 4)
            if len(o.covariance) == 16
            else None
        )
        return cls(
            o.source_vehicle_id,
            o.object_id,
            o.is_vehicle,
            Pose2D.from_proto(o.T_ego_object),
            (o.velocity_x_mps, o.velocity_y_mps),
            o.length_m,
            o.width_m,
            o.age_s,
            o.seen_by_ego,
            list(o.also_seen_by),
            cov,
        )


@dataclass
class CollisionWarning:
    object_index: int  # into MergedView.objects
    object_id: int
    seen_by_vehicle_id: str
    level: str  # "NONE", "CAUTION" or "WARNING"
    distance_m: float
    closing_speed_mps: float
    time_to_collision_s: Optional[float]  # None when not closing
    safe_gap_m: float
    occluded_from_ego: bool

    @classmethod
    def from_proto(cls, w: map_pb2.CollisionWarning) -> CollisionWarning:
        ttc = w.time_to_collision_s if w.HasField("time_to_collision_s") else None
        return cls(
            w.object_index,
            w.object_id,
            w.seen_by_vehicle_id,
            _enum_name(map_pb2.WarningLevel, w.level, "WARNING_LEVEL_"),
            w.distance_m,
            w.closing_speed_mps,
            ttc,
            w.safe_gap_m,
            w.occluded_from_ego,
        )


@dataclass
class LeftOutVehicle:
    vehicle_id: str
    reason: str  # "NOT_IN_MAP_FRAME", "NO_DATA", "STALE" or "OUTSIDE_RADIUS"
    detail: str


@dataclass
class MergedView:
    """What the vehicles of the ego's map see around it, in its frame (x forward, y left)."""

    map_id: str
    stamp_ns: int
    T_world_ego: Pose2D
    radius_m: float
    grid: OccupancyMap  # in the ego frame; origin = its lower-left corner
    objects: List[MergedObject]  # nearest first
    warnings: List[CollisionWarning]  # soonest first
    vehicle_ids: List[str]  # merged vehicles, the ego first
    left_out: List[LeftOutVehicle]
    proto: Any = _proto_field()

    @classmethod
    def from_proto(cls, r: service_pb2.GetMergedViewResponse) -> MergedView:
        left_out = [
            LeftOutVehicle(
                v.vehicle_id,
                _enum_name(service_pb2.LeftOutReason, v.reason, "LEFT_OUT_REASON_"),
                v.detail,
            )
            for v in r.left_out
        ]
        return cls(
            r.map_id,
            r.stamp_ns,
            Pose2D.from_proto(r.T_world_ego),
            r.radius_m,
            OccupancyMap.from_proto(r.grid),
            [MergedObject.from_proto(o) for o in r.merged_objects],
            [CollisionWarning.from_proto(w) for w in r.warnings],
            [v.vehicle_id for v in r.vehicles],
            left_out,
            r,
        )
