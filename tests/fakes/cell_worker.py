"""`python -m tests.fakes.cell_worker`: `frame worker` whose RealSense cameras are fed on loopback.

    python -m tests.fakes.cell_worker --role robot --cell CELL.yaml \\
        --feed wrist_camera=127.0.0.1:PORT [--feed top_camera=127.0.0.1:PORT]

It runs the production robot worker in this process exactly as `frame worker --role robot --cell
CELL.yaml` does: the same options, settings from the same FRAME_* environment, the cell config
loaded and reported by the same code (app/cli.py: cli_settings, cli_cell_config), and
`run_worker`, which installs the SIGTERM and SIGINT handlers and releases the devices on the
way out. The one difference: each camera named by --feed is a `FedD435i` streaming what a
`CameraFeedServer` at that address serves, and its `rs.device` is handed to the worker through
`camera_devices`, since librealsense lists no software device. The cell config must put that
camera on the `realsense` backend; the device takes the camera's configured serial, so the
adapter's serial check passes as on real hardware. The feeders stop when the worker has
stopped.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import typer

from app.bootstrap import bootstrap
from app.cell.config import CellConfig
from app.cli import cli_cell_config, cli_settings
from tests.fakes.camera_feed import FedD435i, parse_endpoint

CAMERAS = ("wrist_camera", "top_camera")

launcher = typer.Typer(add_completion=False)


def parse_feeds(feeds: list[str], cell: CellConfig) -> dict[str, str]:
    """Camera name -> feed endpoint from NAME=HOST:PORT options; BadParameter naming a bad
    option, a camera named twice, or one the cell config does not put on `realsense`."""
    out: dict[str, str] = {}
    for option in feeds:
        name, sep, endpoint = option.partition("=")
        if not sep or name not in CAMERAS:
            raise typer.BadParameter(f"{option!r}: expected NAME=HOST:PORT with NAME one of "
                                     f"{', '.join(CAMERAS)}", param_hint="--feed")
        if name in out:
            raise typer.BadParameter(f"{name} is fed twice", param_hint="--feed")
        try:
            parse_endpoint(endpoint)
        except ValueError as exc:
            raise typer.BadParameter(str(exc), param_hint="--feed") from None
        backend = getattr(cell.devices, name).backend
        if backend != "realsense":
            raise typer.BadParameter(f"{name} is on the {backend!r} backend in the cell config; "
                                     "only a realsense camera can be fed", param_hint="--feed")
        out[name] = endpoint
    return out


@launcher.command()
def worker(role: Annotated[str, typer.Option(help="robot | profiler | model")],
           feed: Annotated[list[str] | None, typer.Option(
               help="NAME=HOST:PORT: stream camera NAME from a CameraFeedServer (repeat)")] = None,
           data_dir: Annotated[Path | None, typer.Option(
               help="data folder (default $FRAME_DATA_DIR or .frame)")] = None,
           database_url: Annotated[str | None, typer.Option(
               help="ledger URL (default SQLite in the data folder)")] = None,
           log_format: Annotated[Literal["json", "text"] | None, typer.Option(
               help="json | text (default $FRAME_LOG_FORMAT or text)")] = None,
           cell: Annotated[Path | None, typer.Option(
               help="cell configuration (default $FRAME_CELL_CONFIG)")] = None) -> None:
    """Run one worker process of a role, its fed cameras streaming from their feeds."""
    from app.workers.main import ROLES, run_worker

    if role not in ROLES:
        raise typer.BadParameter(f"role must be one of {', '.join(ROLES)}", param_hint="--role")
    settings = cli_settings(data_dir, database_url)
    if log_format is not None:
        settings = settings.model_copy(update={"log_format": log_format})
    cell_path = cell or settings.cell_config
    if cell_path is None:
        raise typer.BadParameter("fed cameras are devices of a cell configuration; give one",
                                 param_hint="--cell")
    cell_config = cli_cell_config(cell_path)
    endpoints = parse_feeds(feed or [], cell_config)
    if endpoints and role != "robot":
        raise typer.BadParameter(f"the cameras belong to the robot role, not {role}",
                                 param_hint="--feed")
    cameras = {name: FedD435i(endpoint, getattr(cell_config.devices, name), name=name)
               for name, endpoint in endpoints.items()}
    for camera in cameras.values():
        camera.start()
    try:
        run_worker(role, bootstrap(settings), cell_config=cell_config,
                   camera_devices={name: camera.device for name, camera in cameras.items()})
    except ValueError as exc:
        raise typer.BadParameter(str(exc), param_hint="--cell") from None
    finally:
        for camera in cameras.values():
            camera.stop()


if __name__ == "__main__":
    launcher()
