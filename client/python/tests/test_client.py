"""FleetClient against an in-process fake FleetSlam service (grpc's own server, no fleetslam)."""

import os
import tempfile
import threading
import unittest
from concurrent import futures

import grpc

from fleetslam import FleetClient, FleetSlamError, LogFormatError
from fleetslam.logfile import write_log
from fleetslam.v1 import log_pb2, service_pb2, service_pb2_grpc


class FakeService(service_pb2_grpc.FleetSlamServicer):
    """A few RPCs; Ingest acks every 4 messages and ends stream 1 after 10 with UNAVAILABLE."""

    def __init__(self):
        self.metadata = []
        self.registrations = 0
        self.streams = 0
        self.last_accepted = 0
        self.applied = []
        self.lock = threading.Lock()

    def GetStatus(self, request, context):
        self.metadata.append(dict(context.invocation_metadata()))
        return service_pb2.GetStatusResponse(serving=True, version="fake")

    def RegisterVehicle(self, request, context):
        self.registrations += 1
        return service_pb2.RegisterVehicleResponse(
            created=self.registrations == 1, last_accepted_seq=self.last_accepted
        )

    def GetPose(self, request, context):
        context.abort(
            grpc.StatusCode.NOT_FOUND, f'vehicle "{request.vehicle_id}" is not registered'
        )

    def GetTrajectory(self, request, context):
        r = service_pb2.GetTrajectoryResponse(source=service_pb2.POSE_SOURCE_OPTIMIZED)
        node = r.nodes.add(stamp_ns=42)
        node.T_world_vehicle.x_m = 1.5
        return r

    def GetMap(self, request, context):
        r = service_pb2.GetMapResponse()
        r.grid.resolution_m, r.grid.width, r.grid.height, r.grid.cells = 0.2, 2, 1, bytes([0, 100])
        return r

    def Ingest(self, request_iterator, context):
        with self.lock:
            self.streams += 1
            stream = self.streams
        first = next(request_iterator)
        yield self._ack()
        count = 0
        for request in request_iterator:
            count += 1
            if request.message.seq > self.last_accepted:
                self.last_accepted = request.message.seq
                self.applied.append(request.message.seq)
            if count % 4 == 0:
                yield self._ack()
            if stream == 1 and count == 10:
                context.abort(
                    grpc.StatusCode.UNAVAILABLE,
                    f"{first.open.vehicle_id}: the server is shutting down",
                )
        yield self._ack(final=True)

    def _ack(self, final=False):
        return service_pb2.IngestResponse(
            ack=service_pb2.IngestAck(
                last_accepted_seq=self.last_accepted,
                last_processed_seq=self.last_accepted,
                final=final,
            )
        )


class ClientTest(unittest.TestCase):
    def setUp(self):
        self.service = FakeService()
        self.server = grpc.server(futures.ThreadPoolExecutor(max_workers=4))
        service_pb2_grpc.add_FleetSlamServicer_to_server(self.service, self.server)
        self.port = self.server.add_insecure_port("127.0.0.1:0")
        self.server.start()
        self.client = FleetClient(f"127.0.0.1:{self.port}", timeout_s=10, token="s3cret")
        self.client.wait_ready(5)

    def tearDown(self):
        self.client.close()
        self.server.stop(None).wait()

    def test_the_token_goes_as_bearer_metadata(self):
        self.assertTrue(self.client.status().serving)
        self.assertEqual(self.service.metadata[0]["authorization"], "Bearer s3cret")

    def test_errors_carry_the_code_and_the_servers_message(self):
        with self.assertRaises(FleetSlamError) as caught:
            self.client.pose("bus")
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertEqual(caught.exception.message, 'pose of bus: vehicle "bus" is not registered')

    def test_unimplemented_rpcs_are_errors_too(self):
        with self.assertRaises(FleetSlamError) as caught:
            self.client.run_final_optimization()
        self.assertEqual(caught.exception.code, grpc.StatusCode.UNIMPLEMENTED)

    def test_queries_come_back_as_arrays(self):
        t = self.client.trajectory("car")
        self.assertEqual((t.stamp_ns.tolist(), t.poses[0, 0], t.source), ([42], 1.5, "OPTIMIZED"))
        self.assertEqual(self.client.map().cells.tolist(), [[0, 100]])

    def test_ingest_resumes_over_grpc_and_registers_again(self):
        from fake_ingest import messages

        self.assertTrue(self.client.register({"vehicle_id": "car"}).created)
        report = self.client.ingest(
            "car", iter(messages(1, 30)), max_in_flight=8, backoff_initial_s=0.01
        )
        self.assertEqual(report.reconnects, 1)
        self.assertEqual(
            self.service.registrations, 2
        )  # registered again before the second stream
        self.assertEqual(self.service.applied, list(range(1, 31)))
        self.assertEqual(report.last_accepted_seq, 30)

    def test_replay_registers_and_streams_a_log(self):
        from fake_ingest import messages

        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "drive.log")
            header = log_pb2.LogHeader()
            header.vehicles.add(vehicle_id="car")
            write_log(
                path,
                header,
                [log_pb2.LogRecord(vehicle_id="car", message=m) for m in messages(1, 30)],
            )
            reports = self.client.replay(path, max_in_flight=8)
            self.assertEqual(list(reports), ["car"])
            self.assertEqual(
                (reports["car"].last_accepted_seq, reports["car"].reconnects), (30, 1)
            )
            self.assertEqual(self.service.applied, list(range(1, 31)))
            with open(path, "r+b") as f:  # a damaged log is the caller's error, not a thread's
                f.truncate(os.path.getsize(path) - 2)
            self.service.last_accepted = 0
            with self.assertRaisesRegex(LogFormatError, "record 29 is truncated"):
                self.client.replay(path, max_in_flight=8)

    def test_wait_ready_gives_up(self):
        self.server.stop(None).wait()
        with FleetClient(f"127.0.0.1:{self.port}") as dead:
            with self.assertRaises(FleetSlamError) as caught:
                dead.wait_ready(0.3)
        self.assertEqual(caught.exception.code, grpc.StatusCode.UNAVAILABLE)


class CredentialsTest(unittest.TestCase):
    def test_channel_credentials_are_passed_through(self):
        server = grpc.server(futures.ThreadPoolExecutor(max_workers=2))
        service_pb2_grpc.add_FleetSlamServicer_to_server(FakeService(), server)
        local = grpc.LocalConnectionType.LOCAL_TCP
        port = server.add_secure_port("127.0.0.1:0", grpc.local_server_credentials(local))
        server.start()
        try:
            with FleetClient(
                f"127.0.0.1:{port}", credentials=grpc.local_channel_credentials(local)
            ) as client:
                self.assertEqual(client.status().version, "fake")
        finally:
            server.stop(None).wait()


if __name__ == "__main__":
    unittest.main()
