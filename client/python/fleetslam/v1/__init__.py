"""The fleetslam.v1 messages and gRPC stubs, generated from proto/ at build time (*_pb2.py, *_pb2_grpc.py)."""
