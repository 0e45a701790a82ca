"""Runs the Python client's unit tests (ctest: fleetslam_python_unit_test; no server needed).

Needs the package built into build/python (on PYTHONPATH). Exits 77, which ctest reports as
skipped, when this interpreter lacks python3-grpcio, python3-protobuf or python3-numpy, or the
stubs were not generated; under CI=true that is a failure instead.
"""

import importlib
import os
import sys
import unittest
from typing import Optional

SKIPPED = 77


def check_environment() -> Optional[int]:
    """None when the tests can run, else the exit code: skipped only without grpc itself."""
    try:
        import grpc  # noqa: F401
    except ImportError:
        problem = f"{sys.executable} cannot import grpc (python3-grpcio; scripts/install-deps.sh)"
        if os.environ.get("CI") == "true":
            print(f"FAILED (CI=true, so not skipped): {problem}")
            return 1
        print(f"SKIPPED: {problem}")
        return SKIPPED
    for module in ("google.protobuf", "numpy", "fleetslam.v1.service_pb2"):
        try:
            importlib.import_module(module)
        except ImportError as e:
            print(f"FAILED: {e} (python3-protobuf, python3-numpy; stubs: target fleetslam_python)")
            return 1
    return None


def main() -> int:
    code = check_environment()
    if code is not None:
        return code
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    suite = unittest.defaultTestLoader.discover(here, pattern="test_*.py")
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
