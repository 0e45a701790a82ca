"""An in-memory stand-in for the server's Ingest handler (server/ingest_handler.cc), for
IngestSession tests.

Like grpc, it reads the request iterator on a thread of its own; it acknowledges every
``ack_every`` messages and on every rejection, sends a final ack after the client half-closes, and
can end a stream with an error after a given number of messages (a restart, a full queue),
optionally losing what it had not stored.
"""

from __future__ import annotations

import queue
import threading
from dataclasses import dataclass
from typing import Dict, Iterator, List, Optional, Set

import grpc

from fleetslam.v1 import sensors_pb2, service_pb2


class FakeRpcError(grpc.RpcError):
    def __init__(self, code: grpc.StatusCode, details: str):
        super().__init__(details)
        self._code = code
        self._details = details

    def code(self) -> grpc.StatusCode:
        return self._code

    def details(self) -> str:
        return self._details


@dataclass
class Failure:
    """End stream ``stream`` (1-based) with ``code`` once it has received ``after`` messages."""

    stream: int
    after: int
    code: grpc.StatusCode = grpc.StatusCode.UNAVAILABLE
    lose_unstored: bool = False  # a crash: accepted but unstored messages are lost
    lose_everything: bool = (
        False  # a restart without the store: the vehicle is unknown until registered again
    )


_END = object()


class FakeIngestServer:
    def __init__(
        self,
        ack_every: int = 8,
        durable: bool = False,
        store_lag: int = 0,
        reject: Optional[Set[int]] = None,
        failures: Optional[List[Failure]] = None,
        final_ack: bool = True,
    ):
        self.ack_every = ack_every
        self.durable = durable
        self.store_lag = store_lag  # stored seq = accepted seq - store_lag (durable servers)
        self.reject = reject or set()
        self.failures: Dict[int, Failure] = {f.stream: f for f in (failures or [])}
        self.final_ack = final_ack
        self.last_accepted = 0
        self.applied: List[int] = []  # seqs applied, in order (a duplicate would appear twice)
        self.received: List[int] = []  # seqs received, over every stream
        self.streams = 0
        self.registrations = 0
        self.known = True
        self.max_ahead = 0  # the most a message's seq ran ahead of the last answered seq
        self.threads: List[threading.Thread] = []
        self._answered = 0  # the highest seq the acks sent so far answer
        self._current: Optional[tuple] = None  # (responses queue, pending ack) of the open stream

    def ack_now(self) -> None:
        """Sends an ack on the open stream now (only while the client waits for one)."""
        out, pending = self._current
        out.put(self._ack(pending))

    def register(self) -> None:
        self.registrations += 1
        self.known = True

    def _stored(self) -> int:
        return max(0, self.last_accepted - self.store_lag) if self.durable else 0

    def _ack(self, pending: service_pb2.IngestAck) -> service_pb2.IngestResponse:
        ack = service_pb2.IngestAck()
        ack.CopyFrom(pending)
        ack.last_accepted_seq = self.last_accepted
        ack.last_processed_seq = self.last_accepted
        ack.last_stored_seq = self._stored()
        ack.durable = self.durable
        self._answered = max(
            [self._answered, self.last_accepted] + [r.seq for r in ack.rejections]
        )
        pending.Clear()
        return service_pb2.IngestResponse(ack=ack)

    def open_stream(
        self, requests: Iterator[service_pb2.IngestRequest]
    ) -> Iterator[service_pb2.IngestResponse]:
        self.streams += 1
        out: "queue.Queue[object]" = queue.Queue()
        thread = threading.Thread(
            target=self._serve, args=(self.streams, requests, out), daemon=True
        )
        self.threads.append(thread)
        thread.start()

        def responses() -> Iterator[service_pb2.IngestResponse]:
            while True:
                item = out.get()
                if item is _END:
                    return
                if isinstance(item, Exception):
                    raise item
                yield item

        return responses()

    def _serve(
        self,
        stream: int,
        requests: Iterator[service_pb2.IngestRequest],
        out: "queue.Queue[object]",
    ) -> None:
        first = next(requests)
        assert first.HasField("open"), "the first request must be open"
        if not self.known:
            out.put(
                FakeRpcError(
                    grpc.StatusCode.NOT_FOUND,
                    f'vehicle "{first.open.vehicle_id}" is not registered',
                )
            )
            return
        pending = service_pb2.IngestAck()
        self._current = (out, pending)
        self._answered = self.last_accepted
        out.put(self._ack(pending))
        failure = self.failures.get(stream)
        since_ack = 0
        count = 0
        for request in requests:
            seq = request.message.seq
            self.received.append(seq)
            self.max_ahead = max(self.max_ahead, seq - self._answered)
            count += 1
            if seq in self.reject:
                pending.rejections.add(
                    seq=seq,
                    code=grpc.StatusCode.INVALID_ARGUMENT.value[0],
                    message=f"seq {seq}: radar_scan.detections[0].range_m: -1 is negative",
                )
                out.put(self._ack(pending))
                since_ack = 0
            else:
                if seq <= self.last_accepted:
                    pending.duplicates += 1
                else:
                    self.last_accepted = seq
                    self.applied.append(seq)
                since_ack += 1
                if since_ack >= self.ack_every:
                    out.put(self._ack(pending))
                    since_ack = 0
            if failure is not None and count >= failure.after:
                if failure.lose_everything:
                    self.last_accepted = 0
                    self.applied.clear()
                    self.known = False
                elif failure.lose_unstored:
                    self.last_accepted = self._stored()
                    self.applied = [s for s in self.applied if s <= self.last_accepted]
                out.put(FakeRpcError(failure.code, f"stream {stream} ended by the test"))
                return
        if self.final_ack:  # after everything accepted is stored and processed
            pending.final = True
            self.store_lag = 0
            out.put(self._ack(pending))
        out.put(_END)


def messages(first: int, last: int) -> List[sensors_pb2.SensorMessage]:
    """Wheel-speed messages with seq first..last, 10 ms apart."""
    return [
        sensors_pb2.SensorMessage(
            seq=s,
            stamp_ns=1_700_000_000_000_000_000 + s * 10_000_000,
            wheel_speed=sensors_pb2.WheelSpeed(speed_mps=5.0),
        )
        for s in range(first, last + 1)
    ]
