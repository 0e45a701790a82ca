"""Streams a fleetslam log into a server and plots the optimised trajectories over the map.

    PYTHONPATH=build/python /usr/bin/python3 client/python/examples/replay_and_plot.py \\
        --server 127.0.0.1:50051 drive.log -o drive.png

Registers the log's vehicles, streams each vehicle's messages (as ``fleetslam replay`` does),
finishes their trajectories (the drive is over: open radar cycles are processed), runs the final
optimisation of every map they belong to, and draws each map's occupancy grid (map_server colours:
occupied black, free white, unknown grey) with every vehicle's optimised trajectory in the map's
world frame (x east, y north) into one PNG.
"""

import argparse
import os
import sys
from typing import Dict, List, Tuple

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import grpc  # noqa: E402
import numpy as np  # noqa: E402

from fleetslam import FleetClient, FleetSlamError, LogFormatError  # noqa: E402
from fleetslam.logfile import LogReader  # noqa: E402
from fleetslam.results import UNKNOWN_CELL, OccupancyMap, Trajectory  # noqa: E402


def map_image(occupancy: np.ndarray) -> np.ndarray:
    """Grey levels for imshow: occupied black, free white, unknown mid-grey."""
    image = 1.0 - occupancy
    image[np.isnan(image)] = 0.5
    return image


def known_bounds(
    grid: OccupancyMap, trajectories: List[Trajectory], margin_m: float = 5.0
) -> Tuple[float, float, float, float]:
    """(min_x, max_x, min_y, max_y) around the observed cells and the trajectories, in the grid."""
    rows, cols = np.nonzero(grid.cells != UNKNOWN_CELL)
    xs = [grid.origin_x_m + cols.min() * grid.resolution_m] if cols.size else []
    xs += [grid.origin_x_m + (cols.max() + 1) * grid.resolution_m] if cols.size else []
    ys = [grid.origin_y_m + rows.min() * grid.resolution_m] if rows.size else []
    ys += [grid.origin_y_m + (rows.max() + 1) * grid.resolution_m] if rows.size else []
    for t in trajectories:
        if len(t):
            xs += [t.poses[:, 0].min(), t.poses[:, 0].max()]
            ys += [t.poses[:, 1].min(), t.poses[:, 1].max()]
    if not xs:
        return grid.extent
    left, right, bottom, top = grid.extent
    return (
        max(left, min(xs) - margin_m),
        min(right, max(xs) + margin_m),
        max(bottom, min(ys) - margin_m),
        min(top, max(ys) + margin_m),
    )


def plot(
    client: FleetClient,
    map_ids: List[str],
    vehicles_by_map: Dict[str, List[str]],
    resolution_m: float,
    out: str,
) -> None:
    """Each map's grid with its vehicles' trajectories, side by side, into the PNG ``out``."""
    figure, axes = plt.subplots(1, len(map_ids), figsize=(9 * len(map_ids), 8), squeeze=False)
    for ax, map_id in zip(axes[0], map_ids):
        grid = client.map(map_id, resolution_m=resolution_m)
        ax.imshow(
            map_image(grid.occupancy()),
            cmap="gray",
            vmin=0.0,
            vmax=1.0,
            origin="lower",
            extent=grid.extent,
            interpolation="nearest",
        )
        trajectories = [client.trajectory(v) for v in vehicles_by_map[map_id]]
        for t in trajectories:
            if len(t) == 0:
                continue
            (line,) = ax.plot(
                t.poses[:, 0],
                t.poses[:, 1],
                linewidth=1.5,
                label=f"{t.vehicle_id} ({len(t)} nodes, {t.source.lower()})",
            )
            ax.plot(t.poses[0, 0], t.poses[0, 1], "o", color=line.get_color(), markersize=5)
            ax.plot(t.poses[-1, 0], t.poses[-1, 1], ">", color=line.get_color(), markersize=6)
        min_x, max_x, min_y, max_y = known_bounds(grid, trajectories)
        ax.set_xlim(min_x, max_x)
        ax.set_ylim(min_y, max_y)
        ax.set_title(
            f"map {map_id}: {grid.width} x {grid.height} cells of {grid.resolution_m:g} m"
        )
        ax.set_xlabel("x east (m)")
        ax.set_ylabel("y north (m)")
        ax.set_aspect("equal")
        ax.legend(loc="best", fontsize="small", title="o start, > end", title_fontsize="small")
    figure.tight_layout()
    figure.savefig(out, dpi=150)
    plt.close(figure)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log", help="fleetslam log file (fleetslam sim, fleetslam dataset)")
    parser.add_argument(
        "--server",
        default=os.environ.get("FLEETSLAM_SERVER", "127.0.0.1:50051"),
        help="HOST:PORT (default: $FLEETSLAM_SERVER or 127.0.0.1:50051)",
    )
    parser.add_argument(
        "--tls-ca",
        default=os.environ.get("FLEETSLAM_TLS_CA", ""),
        help="CA certificate (PEM) to verify a TLS server with (default: $FLEETSLAM_TLS_CA; none: plain text)",
    )
    parser.add_argument(
        "--token",
        default=os.environ.get("FLEETSLAM_TOKEN", ""),
        help="bearer token for a server with a tokens file (default: $FLEETSLAM_TOKEN)",
    )
    parser.add_argument("-o", "--out", required=True, help="PNG to write")
    parser.add_argument(
        "--rate",
        type=float,
        default=0.0,
        help="playback speed: 0 = as fast as the server takes it, 1 = real time",
    )
    parser.add_argument(
        "--resolution",
        type=float,
        default=0.0,
        help="map cell size to draw, a multiple of the map's (default: native)",
    )
    args = parser.parse_args()

    try:
        with LogReader(args.log) as reader:
            header = reader.header
    except (OSError, LogFormatError) as e:
        print(f"replay_and_plot: {e}", file=sys.stderr)
        return 2
    vehicles_by_map: Dict[str, List[str]] = {}
    for v in header.vehicles:
        vehicles_by_map.setdefault(v.map_id or "default", []).append(v.vehicle_id)
    map_ids = sorted(vehicles_by_map)

    credentials = None
    if args.tls_ca:
        try:
            with open(args.tls_ca, "rb") as f:
                credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
        except OSError as e:
            print(f"replay_and_plot: --tls-ca: {e}", file=sys.stderr)
            return 2
    try:
        with FleetClient(args.server, credentials=credentials, token=args.token or None) as client:
            client.wait_ready(5.0)
            reports = client.replay(args.log, rate=args.rate)
            for vehicle_id, r in reports.items():
                print(
                    f"{vehicle_id}: {r.sent} sent, acknowledged up to seq {r.acknowledged_seq}"
                    f"{' durably' if r.durable else ''}, {len(r.rejections)} rejected, "
                    f"{r.reconnects} reconnects"
                )
                for rejection in r.rejections[:5]:
                    print(
                        f"  rejected seq {rejection.seq}: {rejection.message}",
                        file=sys.stderr,
                    )
            for vehicle_id in reports:
                client.finish_trajectory(vehicle_id)
            for map_id in map_ids:
                client.run_final_optimization(map_id)
            plot(client, map_ids, vehicles_by_map, args.resolution, args.out)
    except FleetSlamError as e:
        print(f"replay_and_plot: {e}", file=sys.stderr)
        return 1
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
