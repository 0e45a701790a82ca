"""The Python client against the C++ client on the same simulated drive (ctest: e2e label).

Two fresh fleetslam-servers on loopback: into one the C++ client streams the log (``fleetslam
replay``), into the other the Python client (``FleetClient.replay``); both then finish the
trajectories and run the final optimisation. The Python client must have streamed the same messages
(same seqs, nothing rejected) and the servers must answer the same trajectories and the same map.
The CLI's answers of the first server must also equal the Python client's queries of it, and the
example must draw its PNG.

Exit 77 (skipped) only when this interpreter cannot import grpc (python3-grpcio); under CI=true
that is a failure too.

    e2e_python_client_test.py --server-bin build/bin/fleetslam-server --cli-bin build/bin/fleetslam
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

from e2e_processes import ServerProcess, run_cli

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
VEHICLES = ("demo-car", "demo-car-2")
# Poses are compared to this (metres, radians): the servers run the same deterministic pipeline on
# the same messages, so anything above rounding noise is a difference in what was streamed. (The
# demo drive's cars have GNSS: their pose graphs are independent, so how the two streams interleave
# does not matter, and the final optimisation always reassembles the map, whatever the live
# rebuilds did.)
POSE_TOLERANCE = 1e-9

ARGS = argparse.Namespace()


def Server(directory: str, listen: str = "127.0.0.1:0", state_dir: str = "") -> ServerProcess:
    return ServerProcess(ARGS.server_bin, directory, listen=listen, state_dir=state_dir)


def cli(*args: str, server: str = "") -> str:
    return run_cli(ARGS.cli_bin, *args, server=server)


class PythonClientE2eTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        from fleetslam import FleetClient

        cls.tmp = tempfile.TemporaryDirectory(prefix="fleetslam_python_e2e_")
        cls.log = os.path.join(cls.tmp.name, "drive.log")
        cli(
            "sim",
            "--scenario",
            "demo-loop",
            "--seed",
            "3",
            "--duration",
            "20",
            "-o",
            cls.log,
        )
        cls.servers = []

        # The C++ client.
        cls.cpp = cls._server("cpp")
        cls.cpp_summary = json.loads(
            cli("replay", cls.log, "--no-progress", "--json", server=cls.cpp.address)
        )
        for v in VEHICLES:
            cli("finish", v, server=cls.cpp.address)
        cli("optimize", server=cls.cpp.address)

        # The Python client.
        cls.py = cls._server("python")
        cls.client = FleetClient(cls.py.address, timeout_s=120)
        cls.client.wait_ready(10)
        start = time.monotonic()
        cls.reports = cls.client.replay(cls.log)
        cls.replay_s = time.monotonic() - start
        cls.finished = {v: cls.client.finish_trajectory(v) for v in VEHICLES}
        cls.client.run_final_optimization()
        cls.cpp_client = FleetClient(cls.cpp.address, timeout_s=120)

    @classmethod
    def _server(cls, name):
        server = Server(os.path.join(cls.tmp.name, name))
        cls.servers.append(server)
        return server

    @classmethod
    def tearDownClass(cls):
        for c in ("client", "cpp_client"):
            if hasattr(cls, c):
                getattr(cls, c).close()
        for server in getattr(cls, "servers", []):
            server.stop()
        cls.tmp.cleanup()

    def test_the_same_messages_were_streamed_and_acknowledged(self):
        from fleetslam import read_log

        log = read_log(self.log)
        for v in VEHICLES:
            seqs = [m.seq for m in log.messages(v)]
            report, cpp = self.reports[v], self.cpp_summary["vehicles"][v]
            self.assertEqual(report.sent, len(seqs))
            self.assertEqual(report.sent, cpp["sent"])
            self.assertEqual(report.rejections, [])
            self.assertEqual((report.reconnects, report.duplicates), (0, 0))
            self.assertEqual(report.last_accepted_seq, max(seqs))
            self.assertEqual(report.last_accepted_seq, cpp["last_accepted_seq"])
            self.assertEqual(report.last_processed_seq, cpp["last_processed_seq"])
            self.assertEqual(report.durable, cpp["durable"])
            self.assertEqual(report.acknowledged_seq, cpp["acknowledged_seq"])
            self.assertEqual(self.finished[v], max(seqs))
        py_status, cpp_status = self.client.status(), self.cpp_client.status()
        for v in VEHICLES:
            p, c = py_status.vehicle(v), cpp_status.vehicle(v)
            self.assertEqual(p.messages_accepted, c.messages_accepted)
            self.assertEqual(p.messages_processed, p.messages_accepted)
            self.assertEqual(p.messages_rejected, 0)
            self.assertEqual(p.last_processed_seq, c.last_processed_seq)
            self.assertEqual(p.scans_processed, c.scans_processed)
            self.assertTrue(p.finished and p.optimized)
            # Every counter of the session's pipeline (front end, pose graph, merge) is the same.
            self.assertEqual(p.proto.frontend, c.proto.frontend)
            self.assertEqual(p.proto.pose_graph.nodes, c.proto.pose_graph.nodes)
            self.assertEqual(
                p.proto.pose_graph.loop_closures_added,
                c.proto.pose_graph.loop_closures_added,
            )
        self.assertEqual(
            [v.proto for v in self.client.vehicles()],
            [v.proto for v in self.cpp_client.vehicles()],
        )
        print(
            f"python client: {sum(r.sent for r in self.reports.values())} messages of "
            f"{len(VEHICLES)} vehicles streamed in {self.replay_s:.2f} s"
        )

    def test_the_trajectories_are_the_cpp_clients(self):
        import numpy as np

        worst_m, worst_rad, nodes = 0.0, 0.0, 0
        for v in VEHICLES:
            py, cpp = self.client.trajectory(v), self.cpp_client.trajectory(v)
            self.assertGreater(len(py), 100)
            self.assertEqual(py.source, "OPTIMIZED")
            self.assertEqual(py.source, cpp.source)
            np.testing.assert_array_equal(py.stamp_ns, cpp.stamp_ns)
            dxy = np.abs(py.poses[:, :2] - cpp.poses[:, :2]).max()
            dyaw = np.abs(np.angle(np.exp(1j * (py.poses[:, 2] - cpp.poses[:, 2])))).max()
            self.assertLessEqual(dxy, POSE_TOLERANCE, v)
            self.assertLessEqual(dyaw, POSE_TOLERANCE, v)
            worst_m, worst_rad, nodes = (
                max(worst_m, dxy),
                max(worst_rad, dyaw),
                nodes + len(py),
            )
            # The CLI's JSON of the C++ client's server is what the Python client reads from it.
            j = json.loads(cli("trajectory", v, "--format", "json", server=self.cpp.address))
            self.assertEqual([int(n["stamp_ns"]) for n in j["nodes"]], cpp.stamp_ns.tolist())
            cli_poses = [
                [n["T_world_vehicle"][k] for k in ("x_m", "y_m", "yaw_rad")] for n in j["nodes"]
            ]
            np.testing.assert_array_equal(np.array(cli_poses), cpp.poses)
        print(
            f"trajectories: {nodes} nodes, largest difference {worst_m:.3g} m, {worst_rad:.3g} rad"
        )

    def test_the_map_is_the_cpp_clients(self):
        import numpy as np

        py, cpp = self.client.map(), self.cpp_client.map()
        self.assertEqual(
            (py.width, py.height, py.resolution_m),
            (cpp.width, cpp.height, cpp.resolution_m),
        )
        self.assertEqual((py.origin_x_m, py.origin_y_m), (cpp.origin_x_m, cpp.origin_y_m))
        known = int((py.cells != 255).sum())
        self.assertGreater(known, 10000)
        differing = int((py.cells != cpp.cells).sum())
        self.assertEqual(differing, 0)
        cells_path = os.path.join(self.tmp.name, "cpp-map.json")
        cli("map", "--format", "cells", "-o", cells_path, server=self.cpp.address)
        with open(cells_path) as f:
            j = json.load(f)
        self.assertEqual((j["width"], j["height"]), (cpp.width, cpp.height))
        np.testing.assert_array_equal(
            np.array(j["cells"], dtype=np.uint8).reshape(cpp.height, cpp.width),
            cpp.cells,
        )
        print(
            f"map: {py.width} x {py.height} cells at {py.resolution_m} m, {known} known, "
            f"{differing} differ"
        )

    def test_pose_boundaries_live_grid_and_merged_view_agree_too(self):
        import numpy as np

        for v in VEHICLES:
            py, cpp = self.client.pose(v), self.cpp_client.pose(v)
            self.assertEqual(py, cpp)
            self.assertEqual(py.source, "OPTIMIZED")
            j = json.loads(cli("pose", v, "--json", server=self.cpp.address))
            self.assertEqual(int(j["stamp_ns"]), cpp.stamp_ns)
            self.assertEqual(j["T_world_vehicle"]["x_m"], cpp.T_world_vehicle.x_m)
            py_b, cpp_b = (c.road_boundaries(vehicle_id=v) for c in (self.client, self.cpp_client))
            self.assertEqual(sorted(b.side for b in py_b.boundaries), ["LEFT", "RIGHT"])
            self.assertEqual(len(py_b.boundaries), len(cpp_b.boundaries))
            for a, b in zip(py_b.boundaries, cpp_b.boundaries):
                np.testing.assert_array_equal(a.points, b.points)
            live = [c.map(live_vehicle_id=v).cells for c in (self.client, self.cpp_client)]
            np.testing.assert_array_equal(live[0], live[1])
        # The map's fused lines depend on the order in which the two vehicles' frames reach the map
        # (two C++ replays differ too): both maps have lines, seen by both vehicles.
        for c in (self.client, self.cpp_client):
            lines = c.road_boundaries(map_id="default").boundaries
            self.assertGreater(len(lines), 0)
            self.assertEqual(set(v for b in lines for v in b.vehicle_ids), set(VEHICLES))
        views = [c.merged_view("demo-car", 50.0) for c in (self.client, self.cpp_client)]
        self.assertEqual(views[0].vehicle_ids[0], "demo-car")
        self.assertEqual(views[0].vehicle_ids, views[1].vehicle_ids)
        self.assertEqual(views[0].left_out, views[1].left_out)
        np.testing.assert_array_equal(views[0].grid.cells, views[1].grid.cells)

    def test_a_server_killed_mid_stream_loses_nothing_and_applies_nothing_twice(self):
        # SIGKILL while the Python client streams, a restart on the same port and store: the client
        # reconnects with backoff, registers again and resumes after the recovered last accepted
        # seq.
        # The result equals the uninterrupted C++ client's exactly.
        import numpy as np

        from fleetslam import FleetClient

        state = os.path.join(self.tmp.name, "crash-state")
        first = Server(os.path.join(self.tmp.name, "crash-1"), state_dir=state)
        self.servers.append(first)
        reports, errors = {}, []

        def stream():
            try:
                with FleetClient(first.address, timeout_s=60) as client:
                    # Attempts enough to ride out the recovery on a loaded machine (up to ~20 s).
                    reports.update(client.replay(self.log, max_attempts=40))
            except Exception as error:  # reported below
                errors.append(error)

        streamer = threading.Thread(target=stream)
        streamer.start()
        with FleetClient(first.address, timeout_s=10) as watcher:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                try:
                    accepted = [v.messages_accepted for v in watcher.status().vehicles]
                except Exception:
                    accepted = []
                if accepted and min(accepted) > 1000:
                    break
                time.sleep(0.05)
        first.kill()
        second = self._server_at("crash-2", first.address, state)
        streamer.join(timeout=240)
        self.assertFalse(streamer.is_alive())
        self.assertEqual(errors, [])
        self.assertGreater(min(accepted), 1000)
        with FleetClient(second.address, timeout_s=120) as client:
            status = client.status()
            for v in VEHICLES:
                report = reports[v]
                self.assertGreaterEqual(report.reconnects, 1, v)
                self.assertEqual(report.rejections, [])
                self.assertEqual(report.last_accepted_seq, self.reports[v].last_accepted_seq)
                self.assertEqual(report.acknowledged_seq, report.last_accepted_seq)
                s = status.vehicle(v)
                self.assertEqual(s.last_accepted_seq, report.last_accepted_seq)
                self.assertEqual(s.messages_accepted, s.last_accepted_seq)  # nothing twice
                client.finish_trajectory(v)
            client.run_final_optimization()
            for v in VEHICLES:
                t, expected = client.trajectory(v), self.cpp_client.trajectory(v)
                np.testing.assert_array_equal(t.stamp_ns, expected.stamp_ns)
                self.assertLessEqual(np.abs(t.poses - expected.poses).max(), POSE_TOLERANCE)
            np.testing.assert_array_equal(client.map().cells, self.cpp_client.map().cells)
        print(
            f"killed at {min(accepted)}+ messages accepted per vehicle; reconnects "
            f"{[reports[v].reconnects for v in VEHICLES]}, duplicates "
            f"{[reports[v].duplicates for v in VEHICLES]}"
        )

    @classmethod
    def _server_at(cls, name, address, state_dir):
        server = Server(os.path.join(cls.tmp.name, name), listen=address, state_dir=state_dir)
        cls.servers.append(server)
        return server

    def test_a_vehicle_yaml_registers_as_the_cli_does(self):
        # Registered through the CLI's C++ YAML reader on one server, through the Python reader on
        # the other: the server takes the second as the same description (created false, no
        # ALREADY_EXISTS).
        yaml_path = os.path.join(REPO, "config", "vehicles", "demo-car.yaml")
        from fleetslam import FleetClient, FleetSlamError

        other = self._server("yaml")
        cli("register", "--vehicle", yaml_path, server=other.address)
        with FleetClient(other.address) as client:
            self.assertFalse(client.register(yaml_path).created)
            import yaml

            with open(yaml_path) as f:
                changed = yaml.safe_load(f)
            changed["radars"][0]["max_range_m"] = 100.0  # another rig under the same id
            with self.assertRaises(FleetSlamError) as caught:
                client.register(changed)
            self.assertEqual(caught.exception.code.name, "ALREADY_EXISTS")
            self.assertIn("different rig", caught.exception.message)

    def test_the_example_draws_the_trajectories_over_the_map(self):
        server = self._server("example")
        png = os.path.join(self.tmp.name, "replay.png")
        example = os.path.join(REPO, "client", "python", "examples", "replay_and_plot.py")
        result = subprocess.run(
            [sys.executable, example, "--server", server.address, self.log, "-o", png],
            capture_output=True,
            text=True,
            timeout=300,
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(png), 20000)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server-bin", required=True)
    parser.add_argument("--cli-bin", required=True)
    parser.parse_args(namespace=ARGS)
    sys.path.insert(0, os.path.join(REPO, "client", "python", "tests"))
    from environment import check_environment

    code = check_environment(
        ("google.protobuf", "numpy", "matplotlib", "yaml", "fleetslam.v1.service_pb2"),
        "scripts/install-deps.sh; the stubs: target fleetslam_python",
    )
    if code is not None:
        return code
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(PythonClientE2eTest)
    return 0 if unittest.TextTestRunner(verbosity=2).run(suite).wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
