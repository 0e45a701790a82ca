"""fleetslam.vehicle: vehicle YAML (config/vehicles/*.yaml) and dicts as Vehicle messages."""

import math
import os
import unittest

from fleetslam.vehicle import registration_request, vehicle_from_dict, load_vehicle_yaml
from fleetslam.v1 import service_pb2, vehicle_pb2

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def spec(**overrides):
    s = {
        "vehicle_id": "car-1",
        "radars": [
            {
                "sensor_id": "front",
                "model": "generic_radar",
                "T_vehicle_sensor": {"x_m": 3.5, "y_m": -0.8, "z_m": 0.5, "yaw_rad": -0.785},
                "azimuth_fov_rad": 1.2,
                "min_range_m": 0.5,
                "max_range_m": 80,
                "cycle_time_s": 0.05,
            }
        ],
    }
    s.update(overrides)
    return s


class VehicleTest(unittest.TestCase):
    def test_the_shipped_demo_car(self):
        v = load_vehicle_yaml(os.path.join(REPO, "config", "vehicles", "demo-car.yaml"))
        self.assertEqual((v.vehicle_id, v.map_id, v.fleet_id), ("demo-car", "default", "default"))
        self.assertEqual(
            [r.sensor_id for r in v.rig.radars],
            ["front", "front_left", "front_right", "rear_left", "rear_right"],
        )
        front = v.rig.radars[0]
        self.assertEqual(front.model, vehicle_pb2.RADAR_MODEL_CONTINENTAL_ARS408)
        self.assertEqual((front.max_range_m, front.cycle_time_s), (120.0, 0.072))
        self.assertEqual(v.rig.radars[1].model, vehicle_pb2.RADAR_MODEL_DELPHI_SRR)
        self.assertAlmostEqual(v.rig.gnss_antenna_vehicle_m.z, 1.6)

    def test_yaw_becomes_a_unit_quaternion_about_z(self):
        r = vehicle_from_dict(spec()).rig.radars[0]
        q = r.T_vehicle_sensor.rotation
        self.assertAlmostEqual(q.w, math.cos(-0.785 / 2))
        self.assertAlmostEqual(q.z, math.sin(-0.785 / 2))
        self.assertEqual((q.x, q.y), (0.0, 0.0))
        self.assertAlmostEqual(math.atan2(2 * q.w * q.z, 1 - 2 * q.z * q.z), -0.785)
        self.assertEqual(r.T_vehicle_sensor.translation_m.x, 3.5)
        self.assertEqual(r.range_rms_m, 0.0)  # absent numbers are 0, as in the C++ reader

    def test_unknown_keys_name_the_known_ones(self):
        with self.assertRaisesRegex(
            ValueError, r'vehicle: unknown key "colour" \(known: vehicle_id, map_id'
        ):
            vehicle_from_dict(spec(colour="red"))
        bad = spec()
        bad["radars"][0]["T_vehicle_sensor"]["yaw"] = 1.0
        with self.assertRaisesRegex(
            ValueError, r"radars\[0\].T_vehicle_sensor: unknown key \"yaw\""
        ):
            vehicle_from_dict(bad)

    def test_bad_values(self):
        bad = spec()
        bad["radars"][0]["model"] = "lidar"
        with self.assertRaisesRegex(ValueError, 'model: "lidar" is not one of generic_range'):
            vehicle_from_dict(bad)
        with self.assertRaisesRegex(ValueError, "gnss_antenna_vehicle_m: expected"):
            vehicle_from_dict(spec(gnss_antenna_vehicle_m=[1, 2]))
        with self.assertRaisesRegex(ValueError, r"gnss_antenna_vehicle_m\[1\]: expected a number"):
            vehicle_from_dict(spec(gnss_antenna_vehicle_m=[1, "x", 2]))
        with self.assertRaisesRegex(ValueError, "vehicle_id: expected a string"):
            vehicle_from_dict(spec(vehicle_id=7))

    def test_registration_requests(self):
        request = registration_request(spec(), map_origin=(48.1, 11.5))
        self.assertEqual(request.vehicle.vehicle_id, "car-1")
        self.assertEqual(
            (request.map_origin.latitude_deg, request.map_origin.altitude_m), (48.1, 0.0)
        )
        self.assertEqual(registration_request(request.vehicle).vehicle, request.vehicle)
        again = registration_request(request)
        self.assertEqual(again, request)
        self.assertIsNot(again, request)
        self.assertFalse(
            registration_request(vehicle_pb2.Vehicle(vehicle_id="x")).HasField("map_origin")
        )
        with self.assertRaises(TypeError):
            registration_request(42)
        self.assertIsInstance(request, service_pb2.RegisterVehicleRequest)


if __name__ == "__main__":
    unittest.main()
