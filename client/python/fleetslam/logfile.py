"""Reading and writing fleetslam logs (docs/log-format.md, proto/fleetslam/v1/log.proto).

A log is the 8 bytes ``FLSLMLOG``, a varint-length-delimited ``LogHeader``, then
varint-length-delimited ``LogRecord`` messages until the end of the file: the framing of protobuf's
``SerializeDelimitedToOstream``.
"""

from __future__ import annotations

import itertools
import os
from dataclasses import dataclass, field
from typing import BinaryIO, Iterable, Iterator, List, Union

from fleetslam.v1 import log_pb2, sensors_pb2, service_pb2

MAGIC = b"FLSLMLOG"
FORMAT_VERSION = 1

PathLike = Union[str, "os.PathLike[str]"]


class LogFormatError(ValueError):
    """Not a fleetslam log, an unknown format version, or a truncated or corrupt record."""


@dataclass
class Log:
    """A whole log in memory: its header and its records in sending order."""

    header: log_pb2.LogHeader
    records: List[log_pb2.LogRecord] = field(default_factory=list)

    def messages(self, vehicle_id: str) -> List[sensors_pb2.SensorMessage]:
        """The sensor messages of one vehicle, in seq order (as the log holds them)."""
        return [r.message for r in self.records if r.vehicle_id == vehicle_id]


def _encode_varint(value: int) -> bytes:
    out = bytearray()
    while True:
        byte = value & 0x7F
        value >>= 7
        if value:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def _read_varint(stream: BinaryIO) -> int | None:
    """The next varint; None at a clean end of file, LogFormatError inside a varint."""
    result = 0
    shift = 0
    while True:
        byte = stream.read(1)
        if not byte:
            if shift == 0:
                return None
            raise LogFormatError("the file ends inside a length prefix")
        result |= (byte[0] & 0x7F) << shift
        if not byte[0] & 0x80:
            return result
        shift += 7
        if shift >= 64:
            raise LogFormatError("a length prefix longer than 10 bytes")


def _read_delimited(stream: BinaryIO, message, what: str) -> bool:
    try:
        size = _read_varint(stream)
    except LogFormatError as e:
        raise LogFormatError(f"{what} is truncated or corrupt ({e})") from None
    if size is None:
        return False
    data = stream.read(size)
    if len(data) != size:
        raise LogFormatError(f"{what} is truncated or corrupt ({len(data)} of {size} bytes)")
    try:
        message.ParseFromString(data)
    except Exception as e:  # google.protobuf.message.DecodeError
        raise LogFormatError(f"{what} is truncated or corrupt ({e})") from None
    return True


class LogReader:
    """Reads a log record by record, so that long logs need not fit in memory.

    >>> with LogReader("drive.log") as reader:
    ...     for record in reader: ...
    """

    def __init__(self, path: PathLike):
        self.path = os.fspath(path)
        self._file = open(self.path, "rb")
        try:
            if self._file.read(len(MAGIC)) != MAGIC:
                raise LogFormatError(
                    f'{self.path} is not a fleetslam log (bad magic; expected "FLSLMLOG")'
                )
            self.header = log_pb2.LogHeader()
            if not _read_delimited(self._file, self.header, f"{self.path}: the log header"):
                raise LogFormatError(f"{self.path}: the log header is missing")
            if self.header.format_version != FORMAT_VERSION:
                raise LogFormatError(
                    f"{self.path}: log format version {self.header.format_version} is not "
                    f"supported (this reader reads version {FORMAT_VERSION})"
                )
        except BaseException:
            self._file.close()
            raise
        self.records_read = 0

    def __iter__(self) -> Iterator[log_pb2.LogRecord]:
        while True:
            record = log_pb2.LogRecord()
            if not _read_delimited(self._file, record, f"{self.path}: record {self.records_read}"):
                return
            self.records_read += 1
            yield record

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> LogReader:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def read_log(path: PathLike) -> Log:
    """The whole log at ``path``: header and records (LogFormatError for a damaged file)."""
    with LogReader(path) as reader:
        return Log(reader.header, list(reader))


def iter_messages(path: PathLike, vehicle_id: str) -> Iterator[sensors_pb2.SensorMessage]:
    """One vehicle's sensor messages, streamed from the file (a fresh pass each call)."""
    with LogReader(path) as reader:
        for record in reader:
            if record.vehicle_id == vehicle_id:
                yield record.message


def write_log(
    path: PathLike, header: log_pb2.LogHeader, records: Iterable[log_pb2.LogRecord]
) -> None:
    """Writes a log (format_version is set to this writer's version)."""
    header_copy = log_pb2.LogHeader()
    header_copy.CopyFrom(header)
    header_copy.format_version = FORMAT_VERSION
    with open(os.fspath(path), "wb") as out:
        out.write(MAGIC)
        for message in itertools.chain([header_copy], records):
            data = message.SerializeToString()
            out.write(_encode_varint(len(data)))
            out.write(data)


def registrations(header: log_pb2.LogHeader) -> List[service_pb2.RegisterVehicleRequest]:
    """What ``fleetslam replay`` registers: each vehicle, with the log's geodetic origin if set."""
    requests = []
    for vehicle in header.vehicles:
        request = service_pb2.RegisterVehicleRequest()
        request.vehicle.CopyFrom(vehicle)
        if header.HasField("geodetic_origin"):
            request.map_origin.CopyFrom(header.geodetic_origin)
        requests.append(request)
    return requests
