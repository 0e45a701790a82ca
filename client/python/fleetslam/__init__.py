"""Python client of the fleetslam radar SLAM service (gRPC API fleetslam.v1; docs/clients.md)."""

from fleetslam.logfile import Log, LogFormatError, read_log

__version__ = "0.1.0"

__all__ = ["Log", "LogFormatError", "read_log"]
