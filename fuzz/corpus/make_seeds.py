#!/usr/bin/env python3
"""Writes the binary seeds of fuzz/corpus/: ingest_request, log_file and state_file from the text-format messages
below, with protoc --encode (Debian's protobuf-compiler) against proto/fleetslam/v1; nuscenes_pcd and
nuscenes_tables as core/dataset/testing/nuscenes_fixture.h and nuscenes_reader_test.cc make them.
Run from anywhere: python3 fuzz/corpus/make_seeds.py. The other corpora are text files written by hand."""
import json
import pathlib
import struct
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "fuzz" / "corpus"


def encode(message_type, text, proto):
    return subprocess.run(["protoc", f"--encode=fleetslam.v1.{message_type}", "-I", str(ROOT / "proto"),
                           f"fleetslam/v1/{proto}"], input=text.encode(), check=True, capture_output=True).stdout


def delimited(data):
    out, n = bytearray(), len(data)
    while True:
        byte, n = n & 0x7F, n >> 7
        out.append(byte | (0x80 if n else 0))
        if not n:
            return bytes(out) + data


RADAR = """seq: 7 stamp_ns: 1000000000 radar_scan { sensor_id: "front"
  detections { range_m: 12.5 azimuth_rad: 0.1 range_rate_mps: -3.2 rcs_dbsm: 5 }
  detections { range_m: 40 azimuth_rad: -0.3 elevation_rad: 0.01 rcs_dbsm: -2 range_rms_m: 0.2
               ars408 { cluster_id: 3 dyn_prop: 1 ambig_state: 3 invalid_state: 0 x_rms_m: 0.1 y_rms_m: 0.1
                        vx_mps: 1 vy_mps: 0.5 } } }"""
MESSAGES = {
    "radar": RADAR,
    "wheel": "seq: 1 stamp_ns: 5 wheel_speed { speed_mps: 12.5 }",
    "imu": "seq: 2 stamp_ns: 6 imu { angular_velocity_radps { z: 0.1 } linear_acceleration_mps2 { x: 0.3 z: 9.81 } }",
    "gnss": "seq: 3 stamp_ns: 7 gnss { position { latitude_deg: 48.1 longitude_deg: 11.5 altitude_m: 520 }"
            " horizontal_accuracy_m: 1.5 vertical_accuracy_m: 3 fix_type: FIX_TYPE_DGPS }",
    "cloud": 'seq: 4 stamp_ns: 8 point_cloud { sensor_id: "lidar" xyz_m: [1, 2, 0.5, 3, -1, 1.5] intensity: [0.2, 0.9] }',
}
VEHICLE = """vehicle_id: "car-1" map_id: "default" rig {
  radars { sensor_id: "front" model: RADAR_MODEL_CONTINENTAL_ARS408
           T_vehicle_sensor { translation_m { x: 3.6 z: 0.5 } rotation { w: 1 } }
           azimuth_fov_rad: 1.047 min_range_m: 0.2 max_range_m: 250 cycle_time_s: 0.072
           range_rms_m: 0.3 azimuth_rms_rad: 0.005 range_rate_rms_mps: 0.1 }
  point_clouds { sensor_id: "lidar" T_vehicle_sensor { rotation { w: 1 } } max_range_m: 50 } }"""


def write(name, file, data):
    d = CORPUS / name
    d.mkdir(parents=True, exist_ok=True)
    (d / file).write_bytes(data)


def main():
    for key, text in MESSAGES.items():
        write("ingest_request", key, encode("IngestRequest", f"message {{ {text} }}", "service.proto"))
    write("ingest_request", "open", encode("IngestRequest", 'open { vehicle_id: "car-1" }', "service.proto"))

    header = encode("LogHeader", f'format_version: 1 created_by: "fuzz seed" vehicles {{ {VEHICLE} }}', "log.proto")
    records = [encode("LogRecord", f'vehicle_id: "car-1" message {{ {text} }}', "log.proto") for text in MESSAGES.values()]
    write("log_file", "five_records", b"FLSLMLOG" + delimited(header) + b"".join(delimited(r) for r in records))
    write("log_file", "header_only", b"FLSLMLOG" + delimited(header))

    # A map with a 4x4-cell grid tile (cells 0, 1 and 5 known), a boundary, and a finished vehicle with a pose
    # graph, a submap and a node with a ray.
    tile = ('tiles { first_cell_x: 4 first_cell_y: -8 known: "\\x23\\x00" '
            'log_odds: "\\x00\\x00\\x80\\x3f\\x00\\x00\\x00\\xc0\\x00\\x00\\x00\\x00" }')
    grid = f"resolution_m: 0.1 tile_size_cells: 4 min_log_odds: -5 max_log_odds: 5 {tile}"
    state = f"""format_version: 1 server_version: "0.1.0" saved_unix_ns: 1700000000000000000
      maps {{ map_id: "default" origin {{ latitude_deg: 48.1 longitude_deg: 11.5 }} grid {{ {grid} }}
              boundaries {{ id: 1 x_m: [0, 1, 2] y_m: [3, 3, 3] weight: [1, 2, 1] observations: [1, 2, 1]
                            mass_boundary: 0.6 mass_not_boundary: 0.1 mass_unknown: 0.3 vehicles: ["car-1"] }}
              next_boundary_id: 2 }}
      vehicles {{ vehicle {{ {VEHICLE} }} finished: true messages_accepted: 5 messages_processed: 5
                  last_accepted_seq: 5 last_processed_seq: 5 optimized: true
                  trajectory {{ stamp_ns: 1000 T_world_vehicle {{ x_m: 1 y_m: 2 yaw_rad: 0.3 }} }}
                  trajectory {{ stamp_ns: 2000 T_world_vehicle {{ x_m: 2 y_m: 2 yaw_rad: 0.3 }} }}
                  submaps {{ index: 0 T_world_submap {{ x_m: 1 }} num_scans: 2 grid {{ {grid} }} }}
                  recent_nodes {{ index: 1 T_world_node {{ x_m: 2 y_m: 2 }}
                                  rays {{ origin_x_m: 2 origin_y_m: 2 hit_x_m: 5 hit_y_m: 2 range_sigma_m: 0.1 }} }}
                  pose_graph {{ vertices {{ id: 0 pose {{ x_m: 1 }} fixed: true }} vertices {{ id: 1 pose {{ x_m: 2 }} }}
                                edges {{ from_id: 0 to_id: 1 T_from_to {{ x_m: 1 }}
                                         information_upper: [100, 0, 0, 100, 0, 1000] }} }}
                  scans_processed: 2 detections_inserted: 10 distance_travelled_m: 1 }}"""
    write("state_file", "one_map_one_vehicle", encode("StateFile", state, "state.proto"))
    write("state_file", "empty_map", encode("StateFile", 'format_version: 1 maps { map_id: "m" }', "state.proto"))

    # nuScenes radar PCD: the 18 fields of the ARS 408 (43 bytes a point), with 7 bytes of padding.
    def pcd(points, padding=7):
        head = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                "FIELDS x y z dyn_prop id rcs vx vy vx_comp vy_comp is_quality_valid ambig_state x_rms y_rms "
                "invalid_state pdh0 vx_rms vy_rms\nSIZE 4 4 4 1 2 4 4 4 4 4 1 1 1 1 1 1 1 1\n"
                "TYPE F F F I I F F F F F I I I I I I I I\nCOUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1\n"
                f"WIDTH {len(points)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(points)}\nDATA binary\n")
        body = b"".join(struct.pack("<fffbhfffffbbbbbbbb", *p) for p in points)
        return head.encode() + body + b"\0" * padding
    points = [(20.0, 1.5, 0.0, 0, 1, 5.5, -5.0, 0.2, -0.1, 0.0, 1, 3, 5, 6, 0, 1, 7, 8),
              (35.0, -4.0, 0.0, 1, 2, -3.0, 1.0, 0.0, 0.5, 0.1, 1, 4, 10, 10, 0, 0, 12, 12)]
    write("nuscenes_pcd", "two_points.pcd", pcd(points))
    write("nuscenes_pcd", "no_points.pcd", pcd([], 0))

    # nuScenes tables: the nine JSON texts and the PCD, separated by NULs (fuzz/nuscenes_tables_fuzzer.cc).
    def pose(token, t_us, x):
        return {"token": token, "timestamp": t_us, "rotation": [1, 0, 0, 0], "translation": [x, 0.0, 0.0]}
    def box(token, sample, instance, x, prev, nxt):
        return {"token": token, "sample_token": sample, "instance_token": instance, "translation": [x, 1.0, 0.5],
                "size": [1.8, 4.5, 1.5], "rotation": [0.9238795, 0, 0, 0.3826834], "prev": prev, "next": nxt}
    def row(token, sample, cs, t, file):
        return {"token": token, "sample_token": sample, "ego_pose_token": "p" + token, "calibrated_sensor_token": cs,
                "timestamp": t, "is_key_frame": True, "filename": file}
    tables = [
        [{"token": "sc", "name": "scene-x"}],
        [{"token": "s1", "timestamp": 1000000, "scene_token": "sc"}, {"token": "s2", "timestamp": 1500000, "scene_token": "sc"}],
        [{"token": "r", "channel": "RADAR_FRONT", "modality": "radar"}, {"token": "c", "channel": "CAM_FRONT", "modality": "camera"}],
        [{"token": "cs1", "sensor_token": "r", "translation": [3.4, 0.0, 0.5], "rotation": [1, 0, 0, 0]},
         {"token": "cs2", "sensor_token": "c", "translation": [1, 0, 1.5], "rotation": [1, 0, 0, 0]}],
        [row("d2", "s2", "cs1", 1510000, "samples/RADAR_FRONT/b.pcd"), row("d1", "s1", "cs1", 1010000, "samples/RADAR_FRONT/a.pcd"),
         row("d3", "s1", "cs2", 1000000, "samples/CAM_FRONT/x.jpg")],
        [pose("pd1", 1010000, 1.0), pose("pd2", 1510000, 4.0), pose("pd3", 1000000, 0.9), pose("far", 99000000, 0.0)],
        [box("a1", "s1", "i1", 10.0, "", "a2"), box("a2", "s2", "i1", 12.0, "a1", ""), box("b1", "s1", "i2", 30.0, "", "")],
        [{"token": "i1", "category_token": "k"}, {"token": "i2", "category_token": "k"}],
        [{"token": "k", "name": "vehicle.car"}],
    ]
    write("nuscenes_tables", "tiny_scene", b"".join(json.dumps(t).encode() + b"\0" for t in tables) + pcd(points[:1]))


if __name__ == "__main__":
    main()
