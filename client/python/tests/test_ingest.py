"""IngestSession against FakeIngestServer: acks, back-pressure, resume, rejections, giving up."""

import threading
import unittest

import grpc

from fake_ingest import Failure, FakeIngestServer, messages
from fleetslam.errors import FleetSlamError
from fleetslam.ingest import IngestOptions, IngestSession


def run(server, source, register=True, **options):
    session = IngestSession(
        "car",
        source,
        server.open_stream,
        IngestOptions(**options),
        register_again=server.register if register else None,
        sleep=lambda s: None,
    )
    return session.run()


class IngestTest(unittest.TestCase):
    def tearDown(self):
        for t in getattr(self, "server", FakeIngestServer()).threads:
            t.join(timeout=5)
        stray = [
            t
            for t in threading.enumerate()
            if t is not threading.current_thread() and not t.daemon
        ]
        self.assertEqual(stray, [])

    def test_every_message_once_and_the_final_ack(self):
        self.server = FakeIngestServer(ack_every=8)
        report = run(self.server, messages(1, 100), max_in_flight=16)
        self.assertEqual(self.server.applied, list(range(1, 101)))
        self.assertEqual(
            (report.sent, report.last_accepted_seq, report.acknowledged_seq), (100, 100, 100)
        )
        self.assertEqual((report.reconnects, report.duplicates, report.rejections), (0, 0, []))
        self.assertLessEqual(self.server.max_ahead, 16)

    def test_never_more_than_max_in_flight_beyond_the_answered_seq(self):
        self.server = FakeIngestServer(ack_every=1000)  # acks only when the test says so
        reports = []
        client = threading.Thread(
            target=lambda: reports.append(run(self.server, messages(1, 100), max_in_flight=10))
        )
        client.start()
        self.assertEqual(self._received_when_settled(), 10)
        self.server.ack_now()  # answers up to 10: ten more may go
        self.assertEqual(self._received_when_settled(), 20)
        self.server.ack_every = 1
        self.server.ack_now()
        client.join(timeout=10)
        self.assertEqual(reports[0].last_accepted_seq, 100)
        self.assertLessEqual(self.server.max_ahead, 10)

    def _received_when_settled(self):
        import time

        count, stable_since = -1, time.monotonic()
        while time.monotonic() - stable_since < 0.2:
            if len(self.server.received) != count:
                count, stable_since = len(self.server.received), time.monotonic()
            time.sleep(0.01)
        return count

    def test_rejections_are_reported_and_never_sent_again(self):
        self.server = FakeIngestServer(
            ack_every=8, reject={5, 37}, failures=[Failure(stream=1, after=40)]
        )
        report = run(self.server, messages(1, 60), max_in_flight=16)
        self.assertEqual([r.seq for r in report.rejections], [5, 37])
        self.assertEqual(report.rejections[0].code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("range_m", report.rejections[0].message)
        self.assertEqual(self.server.received.count(37), 1)
        self.assertEqual(self.server.applied, [s for s in range(1, 61) if s not in (5, 37)])

    def test_resumes_after_the_last_accepted_seq_on_unavailable(self):
        # The stream ends after 20 messages, 16 of them acknowledged: 17..20 are sent again and
        # taken as duplicates, nothing is applied twice and the vehicle is registered again before
        # the new stream.
        self.server = FakeIngestServer(ack_every=8, failures=[Failure(stream=1, after=20)])
        report = run(self.server, iter(messages(1, 50)), max_in_flight=64)
        self.assertEqual(self.server.applied, list(range(1, 51)))
        self.assertEqual(
            (report.reconnects, self.server.registrations, self.server.streams), (1, 1, 2)
        )
        self.assertEqual(report.last_accepted_seq, 50)
        self.assertEqual(report.sent, len(self.server.received))

    def test_resource_exhausted_is_retried_too(self):
        self.server = FakeIngestServer(
            ack_every=4,
            failures=[
                Failure(1, 10, grpc.StatusCode.RESOURCE_EXHAUSTED),
                Failure(2, 10, grpc.StatusCode.RESOURCE_EXHAUSTED),
            ],
        )
        report = run(self.server, messages(1, 30), max_in_flight=8)
        self.assertEqual(report.reconnects, 2)
        self.assertEqual(self.server.applied, list(range(1, 31)))

    def test_skips_what_the_server_already_accepted(self):
        self.server = FakeIngestServer(ack_every=8)
        self.server.last_accepted = 25
        report = run(self.server, messages(1, 40))
        self.assertEqual(report.skipped_already_accepted, 25)
        self.assertEqual(report.sent, 15)
        self.assertEqual(self.server.applied, list(range(26, 41)))

    def test_a_crash_of_a_durable_server_loses_nothing_acknowledged(self):
        # Stored lags accepted by 12: after the crash the server resumes at its last stored seq,
        # and the messages above it, forgotten by the server, are still kept by the client and sent
        # again.
        self.server = FakeIngestServer(
            ack_every=8,
            durable=True,
            store_lag=12,
            failures=[Failure(stream=1, after=48, lose_unstored=True)],
        )
        report = run(self.server, iter(messages(1, 80)), max_in_flight=32)
        self.assertEqual(self.server.applied, list(range(1, 81)))
        self.assertTrue(report.durable)
        self.assertEqual(report.acknowledged_seq, 80)

    def test_a_server_that_lost_everything_gets_the_messages_again_from_a_callable(self):
        self.server = FakeIngestServer(
            ack_every=8, failures=[Failure(stream=1, after=30, lose_everything=True)]
        )
        report = run(self.server, lambda: iter(messages(1, 40)))
        self.assertEqual(self.server.applied, list(range(1, 41)))
        self.assertEqual(report.reconnects, 1)

    def test_a_server_that_lost_everything_is_data_loss_for_an_iterator(self):
        self.server = FakeIngestServer(
            ack_every=8, failures=[Failure(stream=1, after=30, lose_everything=True)]
        )
        with self.assertRaises(FleetSlamError) as caught:
            run(self.server, iter(messages(1, 40)))
        self.assertEqual(caught.exception.code, grpc.StatusCode.DATA_LOSS)
        self.assertIsNotNone(caught.exception.report)

    def test_a_stream_level_error_ends_with_the_report(self):
        self.server = FakeIngestServer(
            ack_every=8, failures=[Failure(1, 20, grpc.StatusCode.FAILED_PRECONDITION)]
        )
        with self.assertRaises(FleetSlamError) as caught:
            run(self.server, messages(1, 50))
        error = caught.exception
        self.assertEqual(error.code, grpc.StatusCode.FAILED_PRECONDITION)
        self.assertIn("stream 1 ended by the test", error.message)
        self.assertEqual(error.report.last_accepted_seq, 16)
        self.assertEqual(self.server.streams, 1)

    def test_gives_up_after_max_attempts(self):
        self.server = FakeIngestServer(ack_every=8, failures=[Failure(n, 5) for n in range(1, 10)])
        with self.assertRaises(FleetSlamError) as caught:
            run(self.server, messages(1, 50), max_attempts=3)
        self.assertEqual(caught.exception.code, grpc.StatusCode.UNAVAILABLE)
        self.assertEqual((self.server.streams, caught.exception.report.reconnects), (3, 2))

    def test_not_found_is_retried_only_with_a_registration(self):
        self.server = FakeIngestServer()
        self.server.known = False
        with self.assertRaises(FleetSlamError) as caught:
            run(self.server, messages(1, 5), register=False)
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)
        self.server = FakeIngestServer(ack_every=2)
        self.server.known = False
        report = run(self.server, messages(1, 5))
        self.assertEqual((report.reconnects, self.server.applied), (1, [1, 2, 3, 4, 5]))

    def test_a_stream_without_its_final_ack_is_opened_again(self):
        self.server = FakeIngestServer(ack_every=8, final_ack=False)
        with self.assertRaises(FleetSlamError) as caught:
            run(self.server, messages(1, 10), max_attempts=2)
        self.assertEqual(caught.exception.code, grpc.StatusCode.UNAVAILABLE)
        self.assertIn("final acknowledgement", caught.exception.message)
        self.assertEqual(self.server.applied, list(range(1, 11)))

    def test_an_error_of_the_source_is_raised_after_the_stream_ends(self):
        def broken():
            yield from messages(1, 10)
            raise ValueError("record 11 is truncated")

        self.server = FakeIngestServer(ack_every=4)
        with self.assertRaisesRegex(ValueError, "record 11"):
            run(self.server, broken())
        self.assertEqual(self.server.applied, list(range(1, 11)))

    def test_rate_paces_by_stamp(self):
        import time

        self.server = FakeIngestServer(ack_every=4)
        start = time.monotonic()
        run(self.server, messages(1, 21), rate=2.0)  # 200 ms of data at twice real time
        self.assertGreaterEqual(time.monotonic() - start, 0.09)

    def test_options_are_checked(self):
        with self.assertRaises(ValueError):
            IngestOptions(max_in_flight=0).validate()
        with self.assertRaises(ValueError):
            IngestOptions(rate=-1).validate()


if __name__ == "__main__":
    unittest.main()
