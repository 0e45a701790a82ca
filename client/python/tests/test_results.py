"""fleetslam.results: API messages as dataclasses and numpy arrays."""

import math
import unittest

import grpc
import numpy as np

from fleetslam.errors import FleetSlamError, status_code_from_int
from fleetslam.results import (
    OccupancyMap,
    Pose,
    Rejection,
    RoadBoundaries,
    ServerStatus,
    Trajectory,
)
from fleetslam.v1 import map_pb2, service_pb2


class ResultsTest(unittest.TestCase):
    def test_grid_rows_start_at_the_bottom(self):
        grid = map_pb2.OccupancyGrid(
            resolution_m=0.5,
            origin_x_m=-2.0,
            origin_y_m=10.0,
            width=3,
            height=2,
            cells=bytes([0, 50, 100, 255, 255, 7]),
        )
        m = OccupancyMap.from_proto(grid)
        self.assertEqual(m.cells.shape, (2, 3))
        self.assertEqual(m.cells.dtype, np.uint8)
        self.assertEqual(m.cells[0].tolist(), [0, 50, 100])  # row 0 at origin_y_m
        self.assertEqual(m.extent, (-2.0, -0.5, 10.0, 11.0))
        p = m.occupancy()
        self.assertEqual(p[0].tolist(), [0.0, 0.5, 1.0])
        self.assertTrue(math.isnan(p[1, 0]) and math.isnan(p[1, 1]))
        self.assertAlmostEqual(p[1, 2], 0.07)
        m.cells[0, 0] = 1  # a copy, writable
        image = OccupancyMap.from_proto(map_pb2.OccupancyGrid(resolution_m=0.2, width=2, height=2))
        self.assertTrue((image.cells == 255).all())

    def test_trajectory_arrays(self):
        r = service_pb2.GetTrajectoryResponse(source=service_pb2.POSE_SOURCE_OPTIMIZED)
        for i in range(3):
            node = r.nodes.add(stamp_ns=1_700_000_000_000_000_001 + i)
            node.T_world_vehicle.x_m, node.T_world_vehicle.y_m, node.T_world_vehicle.yaw_rad = (
                i,
                2 * i,
                0.1 * i,
            )
        t = Trajectory.from_proto("car", r)
        self.assertEqual((len(t), t.source), (3, "OPTIMIZED"))
        self.assertEqual(t.stamp_ns.dtype, np.int64)
        self.assertEqual(
            int(t.stamp_ns[0]), 1_700_000_000_000_000_001
        )  # exact, not through a double
        self.assertEqual(t.poses.shape, (3, 3))
        self.assertEqual(t.poses[2].tolist(), [2.0, 4.0, 0.2])
        self.assertEqual(t.as_array().shape, (3, 4))
        self.assertAlmostEqual(t.as_array()[0, 0], 1.7e9)
        empty = Trajectory.from_proto("car", service_pb2.GetTrajectoryResponse())
        self.assertEqual((len(empty), empty.poses.shape), (0, (0, 3)))

    def test_pose_covariance_and_source(self):
        r = service_pb2.GetPoseResponse(
            stamp_ns=5, source=service_pb2.POSE_SOURCE_EKF, last_processed_seq=9
        )
        r.covariance.values.extend([1, 0, 0, 0, 2, 0, 0, 0, 3])
        pose = Pose.from_proto(r)
        self.assertEqual(pose.source, "EKF")
        self.assertEqual(np.diag(pose.covariance).tolist(), [1.0, 2.0, 3.0])
        self.assertIsNone(Pose.from_proto(service_pb2.GetPoseResponse()).covariance)

    def test_status_keeps_the_whole_message(self):
        r = service_pb2.GetStatusResponse(serving=True, version="0.1.0")
        v = r.vehicles.add(vehicle_id="car", messages_accepted=12)
        v.pose_graph.nodes = 4
        r.maps.add(map_id="default")
        s = ServerStatus.from_proto(r)
        self.assertEqual(s.vehicle("car").messages_accepted, 12)
        self.assertEqual(s.vehicle("car").proto.pose_graph.nodes, 4)
        self.assertIsNone(s.maps[0].extent)
        with self.assertRaises(KeyError):
            s.vehicle("bus")

    def test_boundaries(self):
        r = service_pb2.GetRoadBoundariesResponse(stamp_ns=3)
        b = r.boundaries.add(track_id=2, side=map_pb2.BOUNDARY_SIDE_LEFT, segment_confidence=[0.9])
        b.points.add(x_m=1, y_m=2, yaw_rad=0)
        b.points.add(x_m=3, y_m=2, yaw_rad=0)
        out = RoadBoundaries.from_proto(r)
        self.assertEqual(out.boundaries[0].side, "LEFT")
        self.assertEqual(out.boundaries[0].points.shape, (2, 3))
        self.assertIsNone(out.T_world_vehicle)

    def test_errors_and_codes(self):
        self.assertEqual(status_code_from_int(3), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(status_code_from_int(99), grpc.StatusCode.UNKNOWN)
        rejection = Rejection.from_proto(service_pb2.Rejection(seq=4, code=3, message="range_m"))
        self.assertEqual(rejection.code, grpc.StatusCode.INVALID_ARGUMENT)
        error = FleetSlamError(grpc.StatusCode.NOT_FOUND, 'vehicle "x" is not registered')
        self.assertEqual(str(error), 'NOT_FOUND: vehicle "x" is not registered')


if __name__ == "__main__":
    unittest.main()
