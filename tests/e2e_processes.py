"""The real fleetslam-server and CLI as the Python e2e tests start them (tests/e2e_*_test.py)."""

import os
import signal
import subprocess
import time

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def wait_for_file(path: str, process: subprocess.Popen, timeout_s: float) -> str:
    """The stripped content of `path` once it is written (a --ready-file), or "" if the process ended first."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and process.poll() is None:
        if os.path.exists(path):
            with open(path) as f:
                text = f.read().strip()
            if text:
                return text
        time.sleep(0.05)
    return ""


def stop_process(process: subprocess.Popen, timeout_s: float = 30) -> int:
    """SIGTERM, then SIGKILL after `timeout_s`; the exit code."""
    if process.poll() is None:
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    return process.returncode


class ServerProcess:
    """fleetslam-server on loopback (a free port unless ``listen`` names one), its own state."""

    def __init__(self, server_bin: str, directory: str, listen: str = "127.0.0.1:0", state_dir: str = ""):
        os.makedirs(directory)
        self.log_path = os.path.join(directory, "server.log")
        ready = os.path.join(directory, "ready")
        command = [server_bin, "--config", os.path.join(REPO, "config", "server.yaml")]
        command += ["--insecure", "--listen", listen, "--ready-file", ready]  # loopback only
        command += ["--state-dir", state_dir or os.path.join(directory, "state")]
        with open(self.log_path, "wb") as log:
            self.process = subprocess.Popen(
                command, stdout=log, stderr=subprocess.STDOUT, cwd=directory
            )
        self.address = wait_for_file(ready, self.process, 60)  # a restart recovers its store first
        if not self.address:
            self.kill()
            with open(self.log_path) as f:
                raise RuntimeError(f"fleetslam-server did not start: {f.read()[-2000:]}")

    def kill(self) -> None:
        """SIGKILL, as a crash: nothing of the shutdown runs."""
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()

    def stop(self) -> int:
        return stop_process(self.process)


def run_cli(cli_bin: str, *args: str, server: str = "", timeout_s: float = 300) -> str:
    """The CLI's standard output; AssertionError with its stderr when it fails."""
    command = [cli_bin] + (["--server", server] if server else []) + list(args)
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout_s)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(command)}: exit {result.returncode}\n{result.stderr}")
    return result.stdout
