"""fleetslam.logfile: the log format of docs/log-format.md, written and read back."""

import os
import tempfile
import unittest

from fleetslam import LogFormatError, read_log
from fleetslam.logfile import LogReader, _encode_varint, iter_messages, registrations, write_log
from fleetslam.v1 import geometry_pb2, log_pb2


def header():
    h = log_pb2.LogHeader(created_by="test", description="two cars")
    h.vehicles.add(vehicle_id="a", map_id="m")
    h.vehicles.add(vehicle_id="b")
    h.geodetic_origin.CopyFrom(
        geometry_pb2.GeodeticPoint(latitude_deg=48.1, longitude_deg=11.5, altitude_m=500)
    )
    return h


def records(n):
    out = []
    for i in range(n):
        r = log_pb2.LogRecord(vehicle_id="ab"[i % 2])
        r.message.seq = i // 2 + 1
        r.message.stamp_ns = 1_700_000_000_000_000_000 + i
        if i % 3 == 0:
            scan = r.message.radar_scan
            scan.sensor_id = "front"
            for k in range(200):  # records over 128 bytes: multi-byte length prefixes
                scan.detections.add(range_m=1.0 + k, azimuth_rad=0.01 * k, range_rate_mps=-0.5)
        else:
            r.message.wheel_speed.speed_mps = 3.0 + i
        out.append(r)
    return out


class LogFileTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.dir.name, "drive.log")

    def tearDown(self):
        self.dir.cleanup()

    def test_round_trip(self):
        written = records(30)
        write_log(self.path, header(), written)
        log = read_log(self.path)
        self.assertEqual(log.header.format_version, 1)
        self.assertEqual(log.header.description, "two cars")
        self.assertEqual(log.records, written)
        self.assertEqual([m.seq for m in log.messages("b")], list(range(1, 16)))
        self.assertEqual(list(iter_messages(self.path, "a")), log.messages("a"))
        with open(self.path, "rb") as f:
            self.assertEqual(f.read(8), b"FLSLMLOG")

    def test_an_empty_log_has_a_header_and_no_records(self):
        write_log(self.path, header(), [])
        self.assertEqual(read_log(self.path).records, [])

    def test_registrations_carry_the_geodetic_origin(self):
        requests = registrations(header())
        self.assertEqual([r.vehicle.vehicle_id for r in requests], ["a", "b"])
        self.assertAlmostEqual(requests[0].map_origin.latitude_deg, 48.1)
        bare = log_pb2.LogHeader()
        bare.vehicles.add(vehicle_id="c")
        self.assertFalse(registrations(bare)[0].HasField("map_origin"))

    def test_bad_magic(self):
        with open(self.path, "wb") as f:
            f.write(b"NOTALOG!")
        with self.assertRaisesRegex(LogFormatError, "not a fleetslam log"):
            read_log(self.path)

    def test_unknown_format_version(self):
        h = header()
        data = h.SerializeToString() + log_pb2.LogHeader(format_version=2).SerializeToString()
        with open(self.path, "wb") as f:
            f.write(b"FLSLMLOG" + _encode_varint(len(data)) + data)
        with self.assertRaisesRegex(LogFormatError, "version 2 is not supported"):
            read_log(self.path)

    def test_a_truncated_record_is_named_by_its_index(self):
        write_log(self.path, header(), records(5))
        size = os.path.getsize(self.path)
        with open(self.path, "r+b") as f:
            f.truncate(size - 3)
        with self.assertRaisesRegex(LogFormatError, "record 4 is truncated"):
            read_log(self.path)
        with LogReader(self.path) as reader:  # the records before it are read
            got = []
            with self.assertRaises(LogFormatError):
                for r in reader:
                    got.append(r)
            self.assertEqual(len(got), 4)

    def test_varints(self):
        self.assertEqual(_encode_varint(0), b"\x00")
        self.assertEqual(_encode_varint(127), b"\x7f")
        self.assertEqual(_encode_varint(300), b"\xac\x02")


if __name__ == "__main__":
    unittest.main()
