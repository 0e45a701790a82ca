"""The live web map in a real browser (ctest: e2e label; docs/clients.md "The live web map").

A fleetslam-server on loopback and `fleetslam web` in front of it; Debian's headless chromium, driven through
the DevTools protocol (python3-websocket), loads the page before anything is streamed, and a simulated two-car
drive is then replayed into the server. Without a reload the page must list both vehicles, receive pose and map
events, and draw map tiles and trajectories on its canvas (pixels of free space and of occupied cells); its
error banner must stay empty and no script error may be thrown. The ego's merged view and its warnings list
must appear. The screenshot is saved (--screenshot). Last, the gRPC server is stopped and the page must say
that it is unreachable. `fleetslam web` itself must refuse a bad --listen and an address in use.

Exit 77 (skipped) when chromium or python3-websocket is missing, except under CI=true (scripts/install-deps.sh
installs both), where that is a failure.

    e2e_web_map_test.py --server-bin build/bin/fleetslam-server --cli-bin build/bin/fleetslam \
        --screenshot build/tests/web_map.png
"""

import argparse
import base64
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.request

from e2e_processes import ServerProcess, run_cli, stop_process, wait_for_file

SKIPPED = 77
ARGS = argparse.Namespace()
VEHICLES = ("highway-car-1", "highway-car-2")
# A canvas with a map on it: the highway is a long thin strip (about 1 % of the fitted view is free space, 0.2 %
# occupied cells and lines), an empty canvas has none of either.
MIN_FREE_FRACTION = 0.002
MIN_DARK_FRACTION = 0.0005

# What the page shows, read in the page: the DOM and the canvas's pixels (map_server colours: free white,
# occupied black, unknown grey 205, the page's background).
PAGE_STATE = """(() => {
  const c = document.getElementById('map');
  if (!c || !window.fleetslam) return 'null';  // not loaded yet
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let free = 0, dark = 0, background = 0;
  for (let k = 0; k < d.length; k += 4) {
    const r = d[k], g = d[k + 1], b = d[k + 2];
    if (r === 205 && g === 205 && b === 205) background++;
    else if (r > 240 && g > 240 && b > 240) free++;
    else if (r < 80 && g < 80 && b < 80) dark++;
  }
  const pixels = d.length / 4;
  const s = window.fleetslam;
  return JSON.stringify({
    vehicles: [...document.querySelectorAll('#vehicles li.vehicle')].map((li) => li.dataset.vehicle),
    vehicle_count_label: document.getElementById('vehicle-count').textContent,
    error: document.getElementById('error').hidden ? '' : document.getElementById('error').textContent,
    body_state: document.body.dataset.state,
    connection: document.getElementById('connection').className,
    connection_text: document.getElementById('connection').textContent,
    ego_image: !document.getElementById('ego-image').hidden,
    warnings_items: document.querySelectorAll('#warnings li').length,
    canvas: [c.width, c.height],
    free_fraction: free / pixels, dark_fraction: dark / pixels, background_fraction: background / pixels,
    stats: s.stats,
  });
})()"""


def environment_problem() -> str:
    if not shutil.which(ARGS.chromium):
        return f"{ARGS.chromium} not found (Debian's chromium; scripts/install-deps.sh)"
    try:
        import websocket  # noqa: F401
    except ImportError:
        return f"{sys.executable} cannot import websocket (python3-websocket; scripts/install-deps.sh)"
    return ""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Browser:
    """Headless chromium with one page, spoken to over the DevTools protocol."""

    def __init__(self, directory: str):
        import websocket

        profile = os.path.join(directory, "profile")
        os.makedirs(profile)
        self.log = open(os.path.join(directory, "chromium.log"), "wb")
        # --no-sandbox: the tests run as root in CI containers, where chromium's sandbox cannot start.
        self.process = subprocess.Popen(
            [ARGS.chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-extensions", "--disable-background-networking", "--remote-debugging-address=127.0.0.1",
             "--remote-debugging-port=0", "--remote-allow-origins=*", f"--user-data-dir={profile}",
             "--window-size=1400,900", "about:blank"],
            stdout=self.log, stderr=subprocess.STDOUT)
        port_file = os.path.join(profile, "DevToolsActivePort")
        text = wait_for_file(port_file, self.process, 60)
        if not text:
            raise RuntimeError(f"chromium did not start (see {self.log.name})")
        port = text.splitlines()[0]
        pages = []
        deadline = time.monotonic() + 30
        while not pages and time.monotonic() < deadline:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
                pages = [t for t in json.load(r) if t.get("type") == "page"]
            time.sleep(0.1)
        if not pages:
            raise RuntimeError("chromium has no page target")
        self.ws = websocket.create_connection(pages[0]["webSocketDebuggerUrl"], timeout=60)
        self.next_id = 0
        self.exceptions = []  # Runtime.exceptionThrown: a script error on the page
        self.console_errors = []
        self.call("Page.enable")
        self.call("Runtime.enable")

    def call(self, method: str, **params):
        self.next_id += 1
        ident = self.next_id
        self.ws.send(json.dumps({"id": ident, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("method") == "Runtime.exceptionThrown":
                details = message["params"]["exceptionDetails"]
                self.exceptions.append(details.get("exception", {}).get("description", details.get("text")))
            elif message.get("method") == "Runtime.consoleAPICalled" and message["params"]["type"] == "error":
                self.console_errors.append(" ".join(str(a.get("value", a.get("description", "")))
                                                    for a in message["params"]["args"]))
            if message.get("id") == ident:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})

    def evaluate(self, expression: str):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"evaluate: {result['exceptionDetails']}")
        return result["result"].get("value")

    def page_state(self):
        """The page's state (PAGE_STATE), or None before it has loaded."""
        return json.loads(self.evaluate(PAGE_STATE))

    def screenshot(self, path: str) -> None:
        data = self.call("Page.captureScreenshot", format="png")["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def close(self) -> None:
        try:
            self.ws.close()
        finally:
            stop_process(self.process, 10)
            self.log.close()


def wait_until(what: str, read, ok, timeout_s: float):
    """Polls read() until ok(value); AssertionError with the last value after `timeout_s`."""
    deadline = time.monotonic() + timeout_s
    value = read()
    while not ok(value):
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout_s} s waiting for {what}; last state:\n"
                                 f"{json.dumps(value, indent=1)}")
        time.sleep(0.25)
        value = read()
    return value


class WebMapE2eTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="fleetslam_web_e2e_")
        self.log = os.path.join(self.tmp.name, "drive.log")
        # The highway: traffic (moving objects) and guardrails (road boundaries) within seconds.
        run_cli(ARGS.cli_bin, "sim", "--scenario", "highway", "--seed", "1", "--duration", "15", "-o", self.log)
        self.server = ServerProcess(ARGS.server_bin, os.path.join(self.tmp.name, "server"))
        self.processes = []

    def tearDown(self):
        for p in self.processes:
            stop_process(p, 10)
        self.server.stop()
        self.tmp.cleanup()

    def start_web(self, *extra: str) -> subprocess.Popen:
        ready = os.path.join(self.tmp.name, f"web-ready-{len(self.processes)}")
        log = open(os.path.join(self.tmp.name, f"web-{len(self.processes)}.log"), "wb")
        process = subprocess.Popen(
            [ARGS.cli_bin, "--server", self.server.address, "web", "--ready-file", ready, *extra],
            stdout=log, stderr=subprocess.STDOUT)
        log.close()
        self.processes.append(process)
        self.url = wait_for_file(ready, process, 30)
        return process

    def test_refuses_a_bad_listen_address(self):
        result = subprocess.run([ARGS.cli_bin, "--server", self.server.address, "web", "--listen", "8080"],
                                capture_output=True, text=True, timeout=30)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("--listen", result.stderr)
        self.assertIn("expected HOST:PORT", result.stderr)
        with socket.socket() as taken:
            taken.bind(("127.0.0.1", 0))
            taken.listen()
            port = taken.getsockname()[1]
            result = subprocess.run([ARGS.cli_bin, "--server", self.server.address, "web", "--listen",
                                     f"127.0.0.1:{port}"], capture_output=True, text=True, timeout=30)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn(f"cannot listen on 127.0.0.1:{port}", result.stderr)

    def test_page_follows_a_drive_in_a_real_browser(self):
        port = free_port()
        web = self.start_web("--listen", f"127.0.0.1:{port}")
        self.assertEqual(self.url, f"http://127.0.0.1:{port}/", f"fleetslam web did not start: exit {web.poll()}")
        browser = Browser(os.path.join(self.tmp.name, "browser"))
        try:
            browser.call("Page.navigate", url=self.url)
            # Before any data: the page is up, connected to the server's updates, and lists nobody.
            empty = wait_until("the page to connect", browser.page_state,
                               lambda s: s is not None and "ok" in s["connection"], 30)
            self.assertEqual(empty["vehicles"], [])
            self.assertEqual(empty["error"], "")

            replay = subprocess.Popen([ARGS.cli_bin, "--server", self.server.address, "replay", self.log,
                                       "--no-progress", "--json"], stdout=subprocess.PIPE, text=True)
            self.processes.append(replay)
            shown = wait_until(
                "both vehicles, pose and map events, tiles and trajectories on the canvas", browser.page_state,
                lambda s: s is not None and sorted(s["vehicles"]) == sorted(VEHICLES) and s["stats"]["poseEvents"] > 0
                and s["stats"]["mapEvents"] > 0 and s["stats"]["tilesDrawn"] > 0
                and s["stats"]["trajectoryPoints"] > 100 and s["free_fraction"] > MIN_FREE_FRACTION
                and s["dark_fraction"] > MIN_DARK_FRACTION, 90)
            self.assertEqual(shown["vehicle_count_label"], "2")
            out, _ = replay.communicate(timeout=120)
            self.assertEqual(replay.returncode, 0)
            self.assertEqual(json.loads(out)["rejected"], 0)

            # Everything processed: the list's counters and the ego's merged view follow without a reload.
            final = wait_until(
                "the ego's merged view and warnings, road boundaries and moving objects", browser.page_state,
                lambda s: s["ego_image"] and s["warnings_items"] > 0 and s["stats"]["boundaryLines"] > 0
                and s["stats"]["objectsDrawn"] > 0, 30)
            time.sleep(3)  # the last tiles and trajectories after the final events
            final = browser.page_state()
            browser.screenshot(ARGS.screenshot)
            print(f"page after the drive: {json.dumps(final)}\nscreenshot: {ARGS.screenshot}")
            self.assertEqual(final["error"], "", "the page shows an error")
            self.assertEqual(final["body_state"], "ready")
            self.assertGreater(final["free_fraction"], MIN_FREE_FRACTION)
            self.assertGreater(final["dark_fraction"], MIN_DARK_FRACTION)
            self.assertLess(final["background_fraction"], 0.99)
            self.assertEqual(browser.exceptions, [], "script errors on the page")
            self.assertEqual(browser.console_errors, [], "console errors on the page")

            # The gRPC server goes away: the page says so instead of freezing on the last picture.
            self.server.stop()
            gone = wait_until("the page to show the server unreachable", browser.page_state,
                              lambda s: "down" in s["connection"], 30)
            self.assertIn("unreachable", gone["connection_text"])
        finally:
            browser.close()
        self.assertEqual(stop_process(web, 10), 0, "fleetslam web exits 0 on SIGTERM")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server-bin", required=True)
    parser.add_argument("--cli-bin", required=True)
    parser.add_argument("--chromium", default="chromium")
    parser.add_argument("--screenshot", default="web_map.png")
    parser.parse_args(namespace=ARGS)
    problem = environment_problem()
    if problem:
        if os.environ.get("CI") == "true":
            print(f"FAILED (CI=true, so not skipped): {problem}")
            return 1
        print(f"SKIPPED: {problem}")
        return SKIPPED
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(WebMapE2eTest)
    return 0 if unittest.TextTestRunner(verbosity=2).run(suite).wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
