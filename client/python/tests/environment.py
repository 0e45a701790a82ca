"""What the Python client's tests need from the interpreter, shared by the unit-test runner and the e2e test.

Skipped (exit 77, which ctest reports as skipped) only when grpc itself cannot be imported, and never
under CI=true; any other missing module is a failure.
"""

import importlib
import os
import sys
from typing import Iterable, Optional

SKIPPED = 77


def check_environment(modules: Iterable[str], hint: str) -> Optional[int]:
    """None when the tests can run, else the exit code to leave with (`hint` says how to get `modules`)."""
    try:
        import grpc  # noqa: F401
    except ImportError:
        problem = f"{sys.executable} cannot import grpc (python3-grpcio; scripts/install-deps.sh)"
        if os.environ.get("CI") == "true":
            print(f"FAILED (CI=true, so not skipped): {problem}")
            return 1
        print(f"SKIPPED: {problem}")
        return SKIPPED
    for module in modules:
        try:
            importlib.import_module(module)
        except ImportError as e:
            print(f"FAILED: {e} ({hint})")
            return 1
    return None
