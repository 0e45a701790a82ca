"""One vehicle's sensor messages through Ingest, as the C++ FleetClient::StreamVehicle does them.

- At most ``max_in_flight`` messages beyond the highest seq the server has answered (accepted or
  rejected), so the client never runs ahead of the server's acknowledgements (back-pressure; the
  server itself stops reading when its queue is full). The server acknowledges every
  ``server.ack_every`` messages (32 by default): ``max_in_flight`` below that would wait for an ack
  that never comes.
- A stream that ends with UNAVAILABLE or RESOURCE_EXHAUSTED (a server restarting, a full queue) is
  opened again after an exponential backoff with full jitter; the registration, when known, is sent
  again first (idempotent: a server that lost the vehicle knows it again). Each new stream resumes
  after the server's last accepted seq: messages sent but not yet acknowledged are kept and sent
  again, and messages at or below that seq are skipped.
- Rejected messages are reported, never sent again. The stream ends after the server's final ack,
  which it sends once everything accepted is processed.
"""

from __future__ import annotations

import collections
import random
import threading
import time
from dataclasses import dataclass
from typing import Callable, Deque, Iterable, Iterator, Optional, Set, Union

import grpc

from fleetslam.errors import FleetSlamError
from fleetslam.results import IngestReport, Rejection
from fleetslam.v1 import sensors_pb2, service_pb2

Messages = Union[
    Iterable[sensors_pb2.SensorMessage], Callable[[], Iterable[sensors_pb2.SensorMessage]]
]
# Opens one Ingest call: takes the request iterator, returns the responses (grpc's stream-stream
# call).
OpenStream = Callable[[Iterator[service_pb2.IngestRequest]], Iterator[service_pb2.IngestResponse]]

RETRYABLE = (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.RESOURCE_EXHAUSTED)


@dataclass
class IngestOptions:
    max_in_flight: int = 4096  # messages beyond the last answered seq; at least server.ack_every
    rate: float = 0.0  # 0 = as fast as the server takes it; 1 = real time by stamp_ns; 2 = twice
    max_attempts: int = 12  # streams opened in all, on UNAVAILABLE / RESOURCE_EXHAUSTED
    backoff_initial_s: float = 0.1  # doubling up to backoff_max_s; each wait uniform in [0, step]
    backoff_max_s: float = 5.0

    def validate(self) -> None:
        if self.max_in_flight < 1:
            raise ValueError(f"max_in_flight must be >= 1, not {self.max_in_flight}")
        if self.rate < 0:
            raise ValueError(f"rate must be >= 0, not {self.rate}")
        if self.max_attempts < 1:
            raise ValueError(f"max_attempts must be >= 1, not {self.max_attempts}")


class IngestSession:
    """One vehicle's messages over as many streams as it takes; run() returns the report."""

    def __init__(
        self,
        vehicle_id: str,
        messages: Messages,
        open_stream: OpenStream,
        options: IngestOptions,
        register_again: Optional[Callable[[], None]] = None,
        sleep: Callable[[float], None] = time.sleep,
        rng: Optional[random.Random] = None,
    ):
        options.validate()
        self.report = IngestReport(vehicle_id=vehicle_id)
        self._vehicle_id = vehicle_id
        self._factory = messages if callable(messages) else None
        self._source: Iterator[sensors_pb2.SensorMessage] = iter(
            messages() if callable(messages) else messages
        )
        self._open_stream = open_stream
        self._options = options
        self._register_again = register_again
        self._sleep = sleep
        self._rng = rng or random.Random()
        # Taken from the source, not yet acknowledged: sent again by the next stream.
        self._unacknowledged: Deque[sensors_pb2.SensorMessage] = collections.deque()
        self._forgotten_seq = 0  # the highest seq dropped from _unacknowledged as acknowledged
        self._rejected: Set[int] = set()
        self._lock = threading.Lock()  # guards _unacknowledged, _forgotten_seq, _rejected

    def run(self) -> IngestReport:
        step = self._options.backoff_initial_s
        for attempt in range(1, self._options.max_attempts + 1):
            try:
                self._stream_once()
                return self.report
            except FleetSlamError as error:
                retry = error.code in RETRYABLE or (
                    error.code == grpc.StatusCode.NOT_FOUND and self._register_again
                )
                if not retry or attempt == self._options.max_attempts:
                    error.report = self.report
                    raise
            self.report.reconnects += 1
            self._sleep(self._rng.uniform(0.0, step))
            step = min(self._options.backoff_max_s, step * 2)
            if self._register_again:
                try:
                    self._register_again()
                except FleetSlamError as error:
                    if error.code not in RETRYABLE:
                        raise FleetSlamError(
                            error.code,
                            f"registering {self._vehicle_id} again: {error.message}",
                            self.report,
                        ) from error
        raise AssertionError("unreachable")

    # One Ingest call: returns after the final ack; FleetSlamError for the status that ended it
    # otherwise.
    def _stream_once(self) -> None:
        stream = _Stream(self)
        try:
            for response in self._open_stream(stream.requests()):
                stream.on_ack(response.ack)
        except grpc.RpcError as error:
            raise FleetSlamError.from_rpc_error(error) from None
        finally:
            stream.stop()
        if stream.source_error is not None:
            raise stream.source_error
        if not stream.final_seen:
            raise FleetSlamError(
                grpc.StatusCode.UNAVAILABLE,
                "the Ingest stream ended without its final acknowledgement",
            )

    def _messages_after(
        self, resume_after: int, stream: _Stream
    ) -> Iterator[sensors_pb2.SensorMessage]:
        """What a stream resuming after ``resume_after`` sends: kept messages, then new ones."""
        with self._lock:
            if resume_after < self._forgotten_seq:
                # The server lost messages it had acknowledged (it restarted without its store):
                # start over.
                if self._factory is None:
                    raise FleetSlamError(
                        grpc.StatusCode.DATA_LOSS,
                        f"{self._vehicle_id}: the server resumes after seq {resume_after} but "
                        f"seq {self._forgotten_seq} was acknowledged and forgotten; pass the "
                        "messages as a callable returning a fresh iterable, so that they can be "
                        "sent again from the start",
                    )
                self._source = iter(self._factory())
                self._unacknowledged.clear()
                self._forgotten_seq = 0
            kept = [
                m
                for m in self._unacknowledged
                if m.seq > resume_after and m.seq not in self._rejected
            ]
        yield from kept
        while True:
            # Taking a message and keeping it are one step, and a stream that ended takes none:
            # grpc may ask an ended stream's iterator for one more request, which must not be lost.
            with self._lock:
                if stream.source_closed:
                    return
                message = next(self._source, None)
                if message is None:
                    return
                if message.seq <= resume_after:
                    self.report.skipped_already_accepted += 1
                    continue
                self._unacknowledged.append(message)
            yield message

    def _on_rejection(self, seq: int) -> None:
        with self._lock:
            self._rejected.add(seq)

    def _forget_acknowledged(self) -> None:
        """Drops kept messages the server acknowledged (durably when it says so) or rejected."""
        acknowledged = self.report.acknowledged_seq
        with self._lock:
            while self._unacknowledged:
                seq = self._unacknowledged[0].seq
                if seq <= acknowledged:
                    self._forgotten_seq = max(self._forgotten_seq, seq)
                elif seq not in self._rejected:
                    break
                self._unacknowledged.popleft()


class _Stream:
    """One Ingest call's state, shared by grpc's request thread and the thread reading acks."""

    def __init__(self, session: IngestSession):
        self._session = session
        self._cond = threading.Condition()
        self._resume_after: Optional[int] = None
        self._answered_seq = 0  # the highest seq answered on this stream (accepted or rejected)
        self._stopped = False
        self.source_closed = False  # guarded by the session's lock
        self.final_seen = False
        self.source_error: Optional[BaseException] = None

    def requests(self) -> Iterator[service_pb2.IngestRequest]:
        session = self._session
        yield service_pb2.IngestRequest(
            open=service_pb2.IngestOpen(vehicle_id=session._vehicle_id)
        )
        with self._cond:
            self._cond.wait_for(lambda: self._stopped or self._resume_after is not None)
            if self._stopped:
                return
            resume_after = self._resume_after
        options = session._options
        wall_start = time.monotonic()
        first_stamp_ns: Optional[int] = None
        try:
            for message in session._messages_after(resume_after, self):
                if options.rate > 0:
                    if first_stamp_ns is None:
                        first_stamp_ns = message.stamp_ns
                    due = wall_start + (message.stamp_ns - first_stamp_ns) * 1e-9 / options.rate
                    with self._cond:
                        if self._cond.wait_for(
                            lambda: self._stopped, timeout=max(0.0, due - time.monotonic())
                        ):
                            return
                with self._cond:
                    self._cond.wait_for(
                        lambda: self._stopped
                        or message.seq <= self._answered_seq + options.max_in_flight
                    )
                    if self._stopped:
                        return
                session.report.sent += 1
                yield service_pb2.IngestRequest(message=message)
        except Exception as error:  # the source failed: end the stream cleanly, then raise it
            self.source_error = error

    def on_ack(self, ack: service_pb2.IngestAck) -> None:
        report = self._session.report
        with self._cond:
            report.last_accepted_seq = ack.last_accepted_seq
            report.last_processed_seq = ack.last_processed_seq
            report.last_stored_seq = ack.last_stored_seq
            report.durable = ack.durable
            report.duplicates += ack.duplicates
            self._answered_seq = max(self._answered_seq, ack.last_accepted_seq)
            for r in ack.rejections:
                report.rejections.append(Rejection.from_proto(r))
                self._session._on_rejection(r.seq)
                self._answered_seq = max(self._answered_seq, r.seq)
            if self._resume_after is None:
                self._resume_after = ack.last_accepted_seq
            self._session._forget_acknowledged()
            if ack.final:
                self.final_seen = True
            self._cond.notify_all()

    def stop(self) -> None:
        """Ends the stream's use of the source (after a message being taken) and its waits."""
        with self._session._lock:
            self.source_closed = True
        with self._cond:
            self._stopped = True
            self._cond.notify_all()
