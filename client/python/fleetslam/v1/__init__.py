"""The fleetslam.v1 messages and stubs: *_pb2.py and *_pb2_grpc.py, generated at build time."""
