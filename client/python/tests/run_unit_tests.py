"""Runs the Python client's unit tests (ctest: fleetslam_python_unit_test; no server needed).

Needs the package built into build/python (on PYTHONPATH). Exits 77, which ctest reports as
skipped, when this interpreter lacks python3-grpcio, python3-protobuf or python3-numpy, or the
stubs were not generated; under CI=true that is a failure instead.
"""

import os
import sys
import unittest

SKIPPED = 77


def missing_requirement() -> str:
    for module in ("grpc", "google.protobuf", "numpy"):
        try:
            __import__(module)
        except ImportError:
            return (
                f"{sys.executable} cannot import {module} (Debian: python3-grpcio "
                "python3-protobuf python3-numpy; scripts/install-deps.sh)"
            )
    try:
        import fleetslam.v1.service_pb2  # noqa: F401 (built by the target fleetslam_python)
    except ImportError as e:
        return f"the fleetslam package and its stubs are not on PYTHONPATH: {e}"
    return ""


def main() -> int:
    problem = missing_requirement()
    if problem:
        if os.environ.get("CI") == "true":
            print(f"FAILED (CI=true, so not skipped): {problem}")
            return 1
        print(f"SKIPPED: {problem}")
        return SKIPPED
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    suite = unittest.defaultTestLoader.discover(here, pattern="test_*.py")
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
