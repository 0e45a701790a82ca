"""FleetClient: the fleetslam.v1 API (proto/fleetslam/v1/service.proto) with plain Python answers.
"""

from __future__ import annotations

import os
import random
import threading
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple, Union

import grpc

from fleetslam import results
from fleetslam.errors import FleetSlamError
from fleetslam.ingest import IngestOptions, IngestSession, Messages
from fleetslam.logfile import Log, LogReader, PathLike, iter_messages, registrations
from fleetslam.vehicle import VehicleSpec, registration_request
from fleetslam.v1 import geometry_pb2, service_pb2, service_pb2_grpc

# Region2D as (min_x_m, min_y_m, max_x_m, max_y_m) in the world frame.
Region = Tuple[float, float, float, float]

# Channel arguments, which ``options`` may override: whole maps come in one answer (256 MB, as the
# C++ client), and a channel that lost its server tries again at least every 5 s (gRPC's default
# grows to 120 s), in step with ingest's own backoff, so that a restarted server is found soon.
DEFAULT_CHANNEL_OPTIONS: Tuple[Tuple[str, Any], ...] = (
    ("grpc.max_receive_message_length", 256 * 1024 * 1024),
    ("grpc.max_reconnect_backoff_ms", 5000),
)


def _region(region: Optional[Region]) -> Optional[geometry_pb2.Region2D]:
    if region is None:
        return None
    min_x, min_y, max_x, max_y = region
    return geometry_pb2.Region2D(min_x_m=min_x, min_y_m=min_y, max_x_m=max_x, max_y_m=max_y)


class FleetClient:
    """A connection to a fleetslam-server.

    ``credentials``: None for an insecure channel, or a grpc.ChannelCredentials (e.g.
    ``grpc.ssl_channel_credentials(root_certificates=...)``) passed through to
    ``grpc.secure_channel``. ``token``: sent with every call as ``authorization: Bearer <token>``
    metadata. ``timeout_s``: the deadline of each unary call (streams have none). Every failed call
    raises FleetSlamError with the gRPC code and the server's message. Use it as a context manager,
    or call close().
    """

    def __init__(
        self,
        address: str,
        credentials: Optional[grpc.ChannelCredentials] = None,
        timeout_s: float = 300.0,
        token: Optional[str] = None,
        options: Sequence[Tuple[str, Any]] = (),
    ):
        channel_options = dict(DEFAULT_CHANNEL_OPTIONS)
        channel_options.update(options)
        if credentials is None:
            self._channel = grpc.insecure_channel(address, options=list(channel_options.items()))
        else:
            self._channel = grpc.secure_channel(
                address, credentials, options=list(channel_options.items())
            )
        self.address = address
        self.timeout_s = timeout_s
        self._metadata: Tuple[Tuple[str, str], ...] = (
            (("authorization", f"Bearer {token}"),) if token else ()
        )
        self._stub = service_pb2_grpc.FleetSlamStub(self._channel)
        self._registrations: Dict[str, service_pb2.RegisterVehicleRequest] = {}

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> FleetClient:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    @property
    def stub(self) -> service_pb2_grpc.FleetSlamStub:
        """The generated stub, for what this layer does not cover (pass ``metadata`` yourself)."""
        return self._stub

    def wait_ready(self, timeout_s: float = 5.0) -> None:
        """Waits until the channel is connected; FleetSlamError UNAVAILABLE after ``timeout_s``."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout_s)
        except grpc.FutureTimeoutError:
            raise FleetSlamError(
                grpc.StatusCode.UNAVAILABLE,
                f"cannot connect to fleetslam-server at {self.address} within {timeout_s} s",
            ) from None

    def _call(self, method: Callable[..., Any], request: Any, what: str) -> Any:
        try:
            return method(request, timeout=self.timeout_s, metadata=self._metadata)
        except grpc.RpcError as error:
            raise FleetSlamError.from_rpc_error(error, what) from None

    # Vehicles and their data.

    def register(
        self, vehicle: VehicleSpec, map_origin: Optional[Sequence[float]] = None
    ) -> results.RegisterResult:
        """Registers a vehicle: a YAML path (config/vehicles/*.yaml), a dict of the same shape, a
        Vehicle or a RegisterVehicleRequest message. Idempotent; a different rig under a registered
        id is ALREADY_EXISTS. ``map_origin`` = (latitude_deg, longitude_deg[, altitude_m]) when
        this registration creates the map.
        """
        request = registration_request(vehicle, map_origin)
        response = self._call(
            self._stub.RegisterVehicle, request, f"register {request.vehicle.vehicle_id}"
        )
        self._registrations[request.vehicle.vehicle_id] = request
        return results.RegisterResult(response.created, response.last_accepted_seq)

    def ingest(
        self,
        vehicle_id: str,
        messages: Messages,
        max_in_flight: int = 4096,
        rate: float = 0.0,
        max_attempts: int = 12,
        backoff_initial_s: float = 0.1,
        backoff_max_s: float = 5.0,
        registration: Optional[VehicleSpec] = None,
    ) -> results.IngestReport:
        """Streams one vehicle's SensorMessages (seq increasing) and waits until the server
        processed them.

        ``messages``: an iterable, or a callable returning a fresh one (needed only to start over
        when a server lost acknowledged data). Honours acknowledgements (at most ``max_in_flight``
        messages beyond the last answered seq; keep it >= server.ack_every), reconnects on
        UNAVAILABLE / RESOURCE_EXHAUSTED with backoff and jitter, resuming after the server's last
        accepted seq, and registers the vehicle again before each reconnect (``registration``, or
        what this client registered for it). Rejected messages are in the report, not retried.
        Raises FleetSlamError (with ``.report``) when it gives up.
        """
        options = IngestOptions(
            max_in_flight=max_in_flight,
            rate=rate,
            max_attempts=max_attempts,
            backoff_initial_s=backoff_initial_s,
            backoff_max_s=backoff_max_s,
        )
        request = (
            registration_request(registration)
            if registration is not None
            else self._registrations.get(vehicle_id)
        )
        register_again = None
        if request is not None:

            def register_again() -> None:
                self._call(self._stub.RegisterVehicle, request, f"register {vehicle_id}")

        def open_stream(
            requests: Iterator[service_pb2.IngestRequest],
        ) -> Iterator[service_pb2.IngestResponse]:
            return self._stub.Ingest(requests, metadata=self._metadata)

        session = IngestSession(
            vehicle_id, messages, open_stream, options, register_again, rng=random.Random()
        )
        return session.run()

    def replay(
        self,
        log: Union[PathLike, Log],
        max_in_flight: int = 4096,
        rate: float = 0.0,
        max_attempts: int = 12,
        backoff_max_s: float = 5.0,
    ) -> Dict[str, results.IngestReport]:
        """What ``fleetslam replay LOG`` does: registers the log's vehicles (with its geodetic
        origin) and streams each vehicle's messages on its own stream, all at once (options as for
        ``ingest``); returns the reports by vehicle id. Once every stream has ended, raises the
        first vehicle's error: a FleetSlamError (with its report), or a LogFormatError for a
        damaged log.
        """
        if isinstance(log, Log):
            header = log.header

            def source(vehicle_id: str) -> Messages:
                return lambda: iter(log.messages(vehicle_id))

        else:
            path = os.fspath(log)
            with LogReader(path) as reader:
                header = reader.header

            def source(vehicle_id: str) -> Messages:
                return lambda: iter_messages(path, vehicle_id)

        for request in registrations(header):
            self.register(request)
        reports: Dict[str, results.IngestReport] = {}
        errors: List[Exception] = []

        def stream(vehicle_id: str) -> None:
            try:
                reports[vehicle_id] = self.ingest(
                    vehicle_id,
                    source(vehicle_id),
                    max_in_flight=max_in_flight,
                    rate=rate,
                    max_attempts=max_attempts,
                    backoff_max_s=backoff_max_s,
                )
            except Exception as error:  # raised in the caller's thread below
                errors.append(error)
                if isinstance(error, FleetSlamError) and error.report is not None:
                    reports[vehicle_id] = error.report

        threads = [
            threading.Thread(target=stream, args=(v.vehicle_id,), name=f"ingest {v.vehicle_id}")
            for v in header.vehicles
        ]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        if errors:
            raise errors[0]
        return reports

    def finish_trajectory(self, vehicle_id: str) -> int:
        """Ends a trajectory once its queued data is processed; returns its last processed seq."""
        response = self._call(
            self._stub.FinishTrajectory,
            service_pb2.FinishTrajectoryRequest(vehicle_id=vehicle_id),
            f"finish {vehicle_id}",
        )
        return response.last_processed_seq

    def run_final_optimization(self, map_id: str = "") -> None:
        """Loop-closure search and a solve to convergence for every vehicle of the map (empty:
        "default")."""
        self._call(
            self._stub.RunFinalOptimization,
            service_pb2.RunFinalOptimizationRequest(map_id=map_id),
            f"final optimization of map {map_id or 'default'}",
        )

    # Queries.

    def status(self) -> results.ServerStatus:
        return results.ServerStatus.from_proto(
            self._call(self._stub.GetStatus, service_pb2.GetStatusRequest(), "status")
        )

    def vehicles(self, map_id: str = "") -> List[results.VehicleInfo]:
        """Registered vehicles (of one map, or of every map when ``map_id`` is empty)."""
        response = self._call(
            self._stub.ListVehicles, service_pb2.ListVehiclesRequest(map_id=map_id), "vehicles"
        )
        return [results.VehicleInfo.from_proto(v) for v in response.vehicles]

    def pose(self, vehicle_id: str) -> results.Pose:
        response = self._call(
            self._stub.GetPose,
            service_pb2.GetPoseRequest(vehicle_id=vehicle_id),
            f"pose of {vehicle_id}",
        )
        return results.Pose.from_proto(response)

    def trajectory(self, vehicle_id: str) -> results.Trajectory:
        response = self._call(
            self._stub.GetTrajectory,
            service_pb2.GetTrajectoryRequest(vehicle_id=vehicle_id),
            f"trajectory of {vehicle_id}",
        )
        return results.Trajectory.from_proto(vehicle_id, response)

    def map(
        self,
        map_id: str = "",
        region: Optional[Region] = None,
        resolution_m: float = 0.0,
        live_vehicle_id: str = "",
    ) -> results.OccupancyMap:
        """A map's occupancy grid (``region``: world (min_x, min_y, max_x, max_y), default all
        mapped; ``resolution_m``: 0 = native, coarser = max over blocks), or with
        ``live_vehicle_id`` that vehicle's live grid (its window with forgetting).
        """
        request = service_pb2.GetMapRequest(
            map_id=map_id, resolution_m=resolution_m, format=service_pb2.MAP_FORMAT_CELLS
        )
        if region is not None:
            request.region.CopyFrom(_region(region))
        if live_vehicle_id:
            request.layer = service_pb2.MAP_LAYER_LIVE
            request.vehicle_id = live_vehicle_id
        response = self._call(
            self._stub.GetMap, request, f"map {live_vehicle_id or map_id or 'default'}"
        )
        return results.OccupancyMap.from_proto(response.grid)

    def road_boundaries(
        self, vehicle_id: str = "", map_id: str = "", region: Optional[Region] = None
    ) -> results.RoadBoundaries:
        """Road boundaries around a vehicle (its latest frame), or a map's fused lines."""
        request = service_pb2.GetRoadBoundariesRequest(vehicle_id=vehicle_id, map_id=map_id)
        if region is not None:
            request.region.CopyFrom(_region(region))
        response = self._call(
            self._stub.GetRoadBoundaries,
            request,
            f"road boundaries of {vehicle_id or 'map ' + map_id}",
        )
        return results.RoadBoundaries.from_proto(response)

    def merged_view(self, ego_vehicle_id: str, radius_m: float) -> results.MergedView:
        """What the vehicles of the ego's map see around it, in its frame, with warnings."""
        request = service_pb2.GetMergedViewRequest(
            ego_vehicle_id=ego_vehicle_id, radius_m=radius_m
        )
        response = self._call(
            self._stub.GetMergedView, request, f"merged view of {ego_vehicle_id}"
        )
        return results.MergedView.from_proto(response)
