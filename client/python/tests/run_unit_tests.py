"""Runs the Python client's unit tests (ctest: fleetslam_python_unit_test; no server needed).

Needs the package built into build/python (on PYTHONPATH). Exits 77, which ctest reports as
skipped, only when this interpreter cannot import grpc (environment.py); under CI=true that is a
failure instead, as is a missing python3-protobuf, python3-numpy or stub module.
"""

import os
import sys
import unittest


def main() -> int:
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    from environment import check_environment

    code = check_environment(
        ("google.protobuf", "numpy", "fleetslam.v1.service_pb2"),
        "python3-protobuf, python3-numpy; stubs: target fleetslam_python",
    )
    if code is not None:
        return code
    suite = unittest.defaultTestLoader.discover(here, pattern="test_*.py")
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
