"""The one exception of the client: a gRPC status from the server (or from the channel)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Optional

import grpc

if TYPE_CHECKING:
    from fleetslam.results import IngestReport


class FleetSlamError(Exception):
    """A call failed: ``code`` is the grpc.StatusCode, ``message`` the server's message naming the
    problem.

    An ``ingest`` that gave up carries its ``report``: what the server acknowledged before the
    error.
    """

    def __init__(self, code: grpc.StatusCode, message: str, report: Optional[IngestReport] = None):
        super().__init__(f"{code.name}: {message}")
        self.code = code
        self.message = message
        self.report = report

    @classmethod
    def from_rpc_error(cls, error: grpc.RpcError, context: str = "") -> FleetSlamError:
        """The error of a failed call (a grpc.RpcError that is a grpc.Call: code(), details())."""
        code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
        details = error.details() if hasattr(error, "details") else str(error)
        message = details or ""
        return cls(code, f"{context}: {message}" if context else message)


def status_code_from_int(value: int) -> grpc.StatusCode:
    """The grpc.StatusCode of a number (as in Rejection.code); UNKNOWN for one gRPC lacks."""
    for code in grpc.StatusCode:
        if code.value[0] == value:
            return code
    return grpc.StatusCode.UNKNOWN
