"""The `frame` command line: serve, worker, demo, sim, measure, replay, ledger verify."""

from __future__ import annotations

import json
from datetime import UTC, datetime
from pathlib import Path
from typing import Annotated, Any, Literal

import typer
import yaml

from app.bootstrap import Settings, bootstrap

cli = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="FRAME service: task-specified active metrological inspection.")
ledger_cli = typer.Typer(no_args_is_help=True, help="Ledger integrity.")
sim_cli = typer.Typer(no_args_is_help=True, help="The simulated cell.")
cli.add_typer(ledger_cli, name="ledger")
cli.add_typer(sim_cli, name="sim")
bench_cli = typer.Typer(no_args_is_help=True, help="The paper's experiments.")
cli.add_typer(bench_cli, name="bench")
keys_cli = typer.Typer(no_args_is_help=True, help="API keys (run on the ledger's host).")
cli.add_typer(keys_cli, name="keys")
cell_cli = typer.Typer(no_args_is_help=True, help="A cell's configuration and preflight.")
cli.add_typer(cell_cli, name="cell")

REPO_SPECS = Path(__file__).resolve().parent.parent / "specs"
DataDir = Annotated[Path | None, typer.Option(help="data folder (default $FRAME_DATA_DIR or "
                                                   ".frame)")]
DbUrl = Annotated[str | None, typer.Option(help="ledger URL (default SQLite in the data folder)")]


def cli_settings(data_dir: Path | None, database_url: str | None) -> Settings:
    """Settings from the environment, with the command line's data folder and ledger URL."""
    overrides: dict[str, Any] = {}
    if data_dir is not None:
        overrides["data_dir"] = data_dir
    if database_url is not None:
        overrides["database_url"] = database_url
    return Settings(**overrides)


def _load(path: Path) -> Any:
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise typer.BadParameter(f"{path}: {exc}") from None


@cli.command()
def serve(host: str = "127.0.0.1", port: int = 8000, data_dir: DataDir = None,
          database_url: DbUrl = None,
          log_format: Annotated[Literal["json", "text"] | None, typer.Option(
              help="json | text (default $FRAME_LOG_FORMAT or text)")] = None) -> None:
    """Run the HTTP API."""
    import uvicorn

    from app.api.app import create_app
    from app.observability import configure_logging

    settings = cli_settings(data_dir, database_url)
    if log_format is not None:
        settings = settings.model_copy(update={"log_format": log_format})
    configure_logging(settings.log_format, settings.log_level)
    container = bootstrap(settings)
    try:
        # log_config=None: uvicorn's own loggers go through the handler configured above.
        uvicorn.run(create_app(container), host=host, port=port, log_level="warning",
                    log_config=None)
    finally:
        container.close()


@cli.command()
def worker(role: Annotated[str, typer.Option(help="robot | profiler | model")],
           backend: str = "sim", data_dir: DataDir = None, database_url: DbUrl = None,
           log_format: Annotated[Literal["json", "text"] | None, typer.Option(
               help="json | text (default $FRAME_LOG_FORMAT or text)")] = None,
           cell: Annotated[Path | None, typer.Option(
               help="cell configuration (frame-cell/1 YAML) choosing each device's backend "
                    "(default $FRAME_CELL_CONFIG)")] = None) -> None:
    """Run one worker process of a role."""
    from app.workers.main import ROLES, run_worker

    if role not in ROLES:
        raise typer.BadParameter(f"role must be one of {', '.join(ROLES)}", param_hint="--role")
    settings = cli_settings(data_dir, database_url)
    if log_format is not None:
        settings = settings.model_copy(update={"log_format": log_format})
    cell_path = cell or settings.cell_config
    if cell_path is not None and backend != "sim":
        raise typer.BadParameter("the cell configuration chooses every device's backend; "
                                 "drop --backend", param_hint="--backend")
    cell_config = cli_cell_config(cell_path) if cell_path is not None else None
    try:
        run_worker(role, bootstrap(settings), backend, cell_config=cell_config)
    except ValueError as exc:
        raise typer.BadParameter(str(exc), param_hint="--cell") from None


@sim_cli.command("place")
def sim_place(serial: str, specimen: Path, spec: Path, configuration: str, seed: int = 1,
              faults: Annotated[str, typer.Option(help="SimFaults as JSON")] = "{}",
              data_dir: DataDir = None) -> None:
    """Put a part (a specimen of a specification) into the simulated cell."""
    from app.sim.world import SimFaults, SimWorld, new_part

    settings = cli_settings(data_dir, None)
    part = new_part(serial, _load(spec), _load(specimen), configuration, seed,
                    SimFaults.model_validate_json(faults))
    SimWorld(settings.world_path).place(part)
    typer.echo(f"placed {serial} ({part.specimen['id']}) in {configuration}, seed {seed}")


@ledger_cli.command("keygen")
def ledger_keygen(
        private: Annotated[Path, typer.Option(help="private key file to write (PEM, mode 0600); "
                                                   "keep it off the ledger's host")],
        public: Annotated[Path, typer.Option(help="public key file to write (PEM)")]) -> None:
    """Make an Ed25519 key pair for signing checkpoints; never overwrites a file."""
    from app.ledger.checkpoint import CheckpointError, generate_key_pair

    try:
        kid = generate_key_pair(private, public)
    except (CheckpointError, OSError) as exc:
        raise typer.BadParameter(str(exc), param_hint="--private/--public") from None
    typer.echo(f"key {kid}: private {private}, public {public}")


@ledger_cli.command("checkpoint")
def ledger_checkpoint(
        key: Annotated[Path, typer.Option(help="private key (PEM) from `frame ledger keygen`")],
        out: Annotated[Path, typer.Option(help="checkpoint file to write (JSON)")],
        data_dir: DataDir = None, database_url: DbUrl = None) -> None:
    """Verify the chain and write its head, signed, to a file an auditor keeps."""
    from app.ledger.checkpoint import (
        CheckpointError,
        load_private_key,
        take_checkpoint,
        write_checkpoint,
    )

    try:
        private_key = load_private_key(key)
    except CheckpointError as exc:
        raise typer.BadParameter(str(exc), param_hint="--key") from None
    c = bootstrap(cli_settings(data_dir, database_url))
    try:
        checkpoint = take_checkpoint(c.ledger, private_key)
    except CheckpointError as exc:
        typer.echo(f"no checkpoint taken: {exc}", err=True)
        raise typer.Exit(1) from None
    finally:
        c.close()
    try:
        write_checkpoint(checkpoint, out)
    except OSError as exc:
        raise typer.BadParameter(f"{out}: {exc.strerror}", param_hint="--out") from None
    typer.echo(f"checkpoint position {checkpoint.position} hash {checkpoint.hash} "
               f"key {checkpoint.key_id} written to {out}")


@ledger_cli.command("verify")
def ledger_verify(
        data_dir: DataDir = None, database_url: DbUrl = None,
        checkpoint: Annotated[Path | None, typer.Option(
            help="a checkpoint file: also prove the ledger still extends it")] = None,
        public_key: Annotated[Path | None, typer.Option(
            help="public key (PEM) the checkpoint was signed with")] = None) -> None:
    """Re-check the hash chain, stream versions, every blob and (given one) a checkpoint;
    exit 1 on any problem."""
    from app.ledger.checkpoint import (
        CheckpointError,
        load_public_key,
        read_checkpoint,
        verify_checkpoint,
    )

    if (checkpoint is None) != (public_key is None):
        raise typer.BadParameter("give --checkpoint and --public-key together",
                                 param_hint="--checkpoint/--public-key")
    held = None
    if checkpoint is not None and public_key is not None:
        try:
            held = read_checkpoint(checkpoint), load_public_key(public_key)
        except CheckpointError as exc:
            raise typer.BadParameter(str(exc), param_hint="--checkpoint/--public-key") from None
    c = bootstrap(cli_settings(data_dir, database_url))
    try:
        report = (c.ledger.verify(c.blobs) if held is None
                  else verify_checkpoint(c.ledger, *held, blobs=c.blobs))
    finally:
        c.close()
    typer.echo(f"checked {report.events_checked} events and {report.blobs_checked} blobs; "
               f"head position {report.head_position} hash {report.head_hash}")
    for p in report.problems:
        typer.echo(f"PROBLEM [{p.kind}] {p.message}", err=True)
    first_bad = next((p.position for p in report.problems if p.position is not None), None)
    if first_bad is not None:
        typer.echo(f"first bad position: {first_bad}", err=True)
    if report.problems:
        raise typer.Exit(1)
    if held is not None:
        typer.echo(f"the ledger extends the checkpoint at {held[0].describe()}")
    typer.echo("ledger verified: no tampering found")


@cli.command()
def replay(episode_id: str, data_dir: DataDir = None, database_url: DbUrl = None) -> None:
    """Re-derive every decision and measurement of an episode from its inputs and blobs."""
    from app import lexicons
    from app.domain.episode.replay import replay as run_replay

    c = bootstrap(cli_settings(data_dir, database_url))
    try:
        ep = c.service.read(episode_id)
        assert ep.state.order is not None
        report = run_replay(c.service.context(ep.state.order.specification), ep.events,
                            c.service.load_scans, lexicons.load_label)
    finally:
        c.close()
    typer.echo(f"episode {episode_id}: {report.events} events, {report.inputs} inputs, "
               f"{report.decisions_checked} decisions re-derived, "
               f"{len(report.divergences)} divergence(s); outcome {report.state.outcome}")
    for d in report.divergences:
        typer.echo(f"DIVERGENCE at version {d.version} ({d.input_type}): {d.message}", err=True)
    if report.divergences:
        raise typer.Exit(1)


@cli.command()
def measure(
    spec: Annotated[Path, typer.Option(help="specification (YAML or JSON)")],
    scan: Annotated[list[Path], typer.Option(help="scan file (frame-scan .npz); give two for "
                                                  "the forward and reverse sweeps of one "
                                                  "acquisition")],
    requirement: Annotated[list[str] | None, typer.Option(help="requirement id (repeat); "
                                                         "default: all on the region")] = None,
    region: Annotated[str | None, typer.Option(help="default: the region the scan names")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
    pose_sync: Annotated[bool, typer.Option(help="place profiles at the recorded robot poses "
                                                 "(when the file has them)")] = True,
) -> None:
    """Measure a stored scan offline, by the same code path as the episode pipeline."""
    from app.domain.episode.measurement import finite, measure_scan
    from app.domain.metrology.scan import ScanFormatError, scan_from_bytes
    from app.domain.spec import SpecificationInvalid, SpecIndex, parse_specification

    try:
        index = SpecIndex(parse_specification(_load(spec)))
    except SpecificationInvalid as exc:
        raise typer.BadParameter(f"{spec}: {exc}", param_hint="--spec") from None
    if not 1 <= len(scan) <= 2:
        raise typer.BadParameter("give one scan file, or two of one acquisition",
                                 param_hint="--scan")
    maps, metas = [], []
    for path in scan:
        try:
            hm, meta = scan_from_bytes(path.read_bytes())
        except (OSError, ScanFormatError) as exc:
            raise typer.BadParameter(f"{path}: {exc}", param_hint="--scan") from None
        maps.append(hm)
        metas.append(meta)
    region = region or maps[0].meta.region_id
    if region not in index.regions:
        raise typer.BadParameter(f"unknown region '{region}'", param_hint="--region")
    reqs = requirement or [r.id for r in index.spec.requirements if r.region == region]
    unknown = [r for r in reqs if r not in index.requirements
               or index.requirements[r].region != region]
    if unknown:
        raise typer.BadParameter(f"not requirements on {region}: {', '.join(unknown)}",
                                 param_hint="--requirement")
    try:
        result = measure_scan(index, maps, region, reqs, pose_sync=pose_sync)
    except ValueError as exc:       # e.g. two sweeps that are not of one acquisition
        raise typer.BadParameter(str(exc), param_hint="--scan") from None
    if as_json:
        typer.echo(json.dumps({
            "region": region, "specification": index.revision, "scans": metas,
            "scan_level_failures": list(result.common_failures),
            "measurements": [{"requirement": m.requirement_id,
                              "characteristic": m.characteristic, "value_mm": m.value_mm,
                              "admissible": m.admissible, "failures": list(m.failures),
                              "details": finite(m.details)} for m in result.measurements],
        }, indent=2, sort_keys=True))
        return
    for m in result.measurements:
        value = "-" if m.value_mm is None else f"{m.value_mm:.4f}"
        state = "ADMITTED" if m.admissible else "REJECTED " + ",".join(m.failures)
        typer.echo(f"{m.requirement_id:12s} {m.characteristic:14s} {value:>10s} mm  {state}")


@cli.command("import-ljx")
def import_ljx(
    batch: Annotated[Path, typer.Argument(help="LJ-X8000 batch dump (GetBatchProfile calls)")],
    out: Annotated[Path, typer.Argument(help="frame-scan .npz to write")],
    region: Annotated[str, typer.Option(help="specification region the patch is on")],
    pitch_v_mm: Annotated[float, typer.Option(help="sweep pitch between profiles, mm")],
    z_center_mm: Annotated[float, typer.Option(help="Z window centre in region-frame w, mm")],
    z_range_mm: Annotated[float, typer.Option(help="Z window height, mm")],
    origin_v_mm: Annotated[float, typer.Option(help="region-frame v of the first profile")] = 0.0,
    calibration_id: str = "uncalibrated",
    direction: int = 1,
) -> None:
    """Convert raw LJ-X8000 batch profiles to a scan file (X start and pitch from the data)."""
    from app.domain.metrology.ljx import LjxFormatError, parse_ljx_batch
    from app.domain.metrology.scan import scan_to_bytes

    try:
        hm = parse_ljx_batch(batch.read_bytes(), pitch_v_mm=pitch_v_mm, origin_v_mm=origin_v_mm,
                             z_center_mm=z_center_mm, z_range_mm=z_range_mm, region_id=region,
                             calibration_id=calibration_id, direction=direction)
    except (OSError, LjxFormatError, ValueError) as exc:
        raise typer.BadParameter(f"{batch}: {exc}", param_hint="batch") from None
    out.write_bytes(scan_to_bytes(hm, {"imported_from": batch.name, "source": "LJ-X8000"}))
    nv, nu = hm.shape
    typer.echo(f"wrote {out}: {nv} profiles x {nu} points, X from {hm.meta.origin_u_mm:.3f} mm "
               f"at {hm.meta.pitch_u_mm * 1000:.2f} µm")


@cli.command("export-scan")
def export_scan(scan: Path, out: Path) -> None:
    """Write a stored scan file as a PLY point cloud (mm, region frame) for a 3-D viewer."""
    from app.domain.metrology.scan import ScanFormatError, scan_from_bytes
    from app.exports import write_ply

    try:
        hm, _ = scan_from_bytes(scan.read_bytes())
    except (OSError, ScanFormatError) as exc:
        raise typer.BadParameter(f"{scan}: {exc}", param_hint="scan") from None
    count = write_ply(hm, out)
    typer.echo(f"wrote {count} points to {out}")


@cli.command()
def demo(data_dir: DataDir = None,
         specimen: Annotated[str, typer.Option(help="conforming | nonconforming")] = "conforming",
         fail_spec: Annotated[bool, typer.Option(help="use the matched FAIL spec")] = False,
         instruction: str = "Verify the bolt pattern is ready for assembly",
         configuration: str = "A-up.E-left", seed: int = 7, timeout: float = 300.0) -> None:
    """Run one episode end to end: API + workers + simulated cell on a fresh SQLite ledger."""
    from app.demo import run_demo

    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    folder = data_dir or Path(".frame") / f"demo-{stamp}"
    code = run_demo(folder, REPO_SPECS, specimen=specimen, fail_spec=fail_spec,
                    instruction=instruction, configuration=configuration, seed=seed,
                    timeout=timeout, order_id=f"demo-{stamp}", echo=typer.echo)
    raise typer.Exit(code)


@keys_cli.command("create")
def keys_create(
        role: Annotated[list[str], typer.Option(help="mes | engineer | reviewer | admin; repeat "
                                                     "for several")],
        label: Annotated[str, typer.Option(help="who or what holds the key")],
        data_dir: DataDir = None, database_url: DbUrl = None) -> None:
    """Issue a key (the first admin key is made this way) and print its token once."""
    from app.access import LOCAL_OPERATOR, AccessService, KeyInvalid

    container = bootstrap(cli_settings(data_dir, database_url))
    try:
        key, token = AccessService(container.ledger).issue(role, label, LOCAL_OPERATOR)
    except KeyInvalid as exc:
        raise typer.BadParameter(str(exc)) from None
    finally:
        container.close()
    typer.echo(f"key {key.key_id} roles {','.join(key.roles)} label {key.label!r}")
    typer.echo(token)


@keys_cli.command("list")
def keys_list(data_dir: DataDir = None, database_url: DbUrl = None) -> None:
    """Every key ever issued (never their secrets)."""
    from app.access import AccessService

    container = bootstrap(cli_settings(data_dir, database_url))
    try:
        for k in AccessService(container.ledger).list():
            state = ("active" if k.active else
                     f"revoked {k.revoked_at:%Y-%m-%d %H:%M} by {k.revoked_by}")
            typer.echo(f"{k.key_id}  {','.join(k.roles):28s} {k.label!r}  issued "
                       f"{k.issued_at:%Y-%m-%d %H:%M} by {k.issued_by}  {state}")
    finally:
        container.close()


@keys_cli.command("revoke")
def keys_revoke(key_id: str, data_dir: DataDir = None, database_url: DbUrl = None) -> None:
    """Revoke a key; it stops working at once."""
    from app.access import LOCAL_OPERATOR, AccessService, KeyNotFound

    container = bootstrap(cli_settings(data_dir, database_url))
    try:
        AccessService(container.ledger).revoke(key_id, LOCAL_OPERATOR)
    except KeyNotFound:
        typer.echo(f"no key {key_id!r}", err=True)
        raise typer.Exit(1) from None
    finally:
        container.close()
    typer.echo(f"revoked {key_id}")


REPORT_FORMATS = ("json", "html", "pdf", "qif")


@cli.command("report")
def report_cmd(
        episode_id: str,
        fmt: Annotated[str, typer.Option("--format", help="json | html | pdf | qif")] = "json",
        qif: Annotated[bool, typer.Option("--qif", help="shorthand for --format qif")] = False,
        out: Annotated[Path | None, typer.Option(help="file to write (default: stdout)")] = None,
        data_dir: DataDir = None, database_url: DbUrl = None) -> None:
    """Write an episode's audit report from the ledger and blob store (no API needed)."""
    import sys

    from app.catalog import SpecificationNotFound
    from app.reports.audit import audit_report
    from app.service import EpisodeNotFound

    fmt = "qif" if qif else fmt.lower()
    if fmt not in REPORT_FORMATS:
        raise typer.BadParameter(f"format must be one of {', '.join(REPORT_FORMATS)}",
                                 param_hint="--format")
    c = bootstrap(cli_settings(data_dir, database_url))
    try:
        ep = c.service.read(episode_id)
        if ep.state.order is None:
            raise EpisodeNotFound(episode_id)
        index = c.catalog.index(ep.state.order.specification)
        report = audit_report(index, ep, c.service.load_scans)
    except EpisodeNotFound:
        typer.echo(f"no episode {episode_id!r} in {c.settings.resolved_database_url}", err=True)
        raise typer.Exit(1) from None
    except SpecificationNotFound as exc:
        typer.echo(f"episode {episode_id}: specification {exc.args[0]} is not in the ledger",
                   err=True)
        raise typer.Exit(1) from None
    finally:
        c.close()
    if fmt == "html":
        from app.reports.html import render_html
        body = render_html(report)
    elif fmt == "pdf":
        from app.reports.pdf import render_pdf
        body = render_pdf(report)
    elif fmt == "qif":
        from app.reports.qif import EpisodeStillOpen, qif_document
        try:
            body = qif_document(report.data, index, created=report.recorded_at)
        except EpisodeStillOpen as exc:
            typer.echo(str(exc), err=True)
            raise typer.Exit(1) from None
    else:
        body = (json.dumps(report.data, indent=2, sort_keys=True) + "\n").encode("utf-8")
    if out is None:
        sys.stdout.buffer.write(body)
        sys.stdout.buffer.flush()
        return
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(body)
    typer.echo(f"wrote {fmt} report of episode {episode_id} ({report.data['outcome']}) to "
               f"{out}", err=True)


CellConfigArg = Annotated[Path, typer.Argument(help="cell configuration (frame-cell/1 YAML)")]


def cli_cell_config(path: Path) -> Any:
    """The validated cell config, or exit 2 with each bad YAML path on its own stderr line."""
    from app.cell.config import CellConfigInvalid, load_cell_config

    try:
        return load_cell_config(path)
    except CellConfigInvalid as exc:
        typer.echo(f"{exc.source}: not a valid cell configuration", err=True)
        for where, message in exc.errors:
            typer.echo(f"  {where}: {message}", err=True)
        raise typer.Exit(2) from None


@cell_cli.command("check")
def cell_check(
        config: CellConfigArg,
        as_json: Annotated[bool, typer.Option("--json", help="print the reports as JSON")] = False,
        timeout: Annotated[float, typer.Option(min=0.1, max=600.0,
                                               help="seconds each device may take")] = 5.0,
        specs: Annotated[Path, typer.Option(exists=True, file_okay=False,
                                            help="specification folder whose part families "
                                                 "need LOOK poses")] = REPO_SPECS,
) -> None:
    """Probe every device of a cell; exit 1 naming each unreachable or misconfigured one."""
    import contextlib
    import sys
    from dataclasses import asdict

    from app.cell.check import (
        check_cell,
        failure_line,
        failures,
        look_views_of,
        render_table,
    )

    cfg = cli_cell_config(config)
    # device SDKs print to stdout (xarm-python-sdk's version banners): keep it the report's
    with contextlib.redirect_stdout(sys.stderr):
        reports = check_cell(cfg, timeout_s=timeout, look_views=look_views_of(specs))
    bad = failures(reports)
    if as_json:
        typer.echo(json.dumps([asdict(r) for r in reports], indent=2))
    else:
        typer.echo(render_table(reports))
        if not bad:
            typer.echo(f"cell {cfg.cell_id}: all {len(reports) - 1} devices ok")
    if bad:
        typer.echo(f"cell {cfg.cell_id}: {len(bad)} problem(s)", err=True)
        for r in bad:
            typer.echo(failure_line(r), err=True)
        raise typer.Exit(1)


@cell_cli.command("show")
def cell_show(config: CellConfigArg) -> None:
    """The validated cell config: each device's backend and endpoint, poses and calibration."""
    from app.cell.check import endpoint
    from app.cell.config import Devices

    cfg = cli_cell_config(config)
    rows = [("DEVICE", "BACKEND", "ENDPOINT")] + [
        (name, getattr(cfg.devices, name).backend, endpoint(getattr(cfg.devices, name)))
        for name in Devices.model_fields]
    widths = [max(len(row[i]) for row in rows) for i in range(2)]
    typer.echo(f"cell {cfg.cell_id}  (D_T = {cfg.scanner_to_table_mm:g} mm)")
    for name, backend, where in rows:
        typer.echo(f"{name.ljust(widths[0])}  {backend.ljust(widths[1])}  {where}")
    looks = ", ".join(f"{family} ({len(views)} views)"
                      for family, views in sorted(cfg.poses.look.items())) or "none"
    typer.echo(f"LOOK poses: {looks}")
    typer.echo(f"scan sweep along {cfg.poses.scan.sweep_axis}, bins: "
               f"{', '.join(sorted(cfg.poses.bins))}")
    calibrated = [name for name, value in cfg.calibration if value is not None]
    typer.echo(f"calibration: {', '.join(calibrated) or 'none'}")


@bench_cli.command("full-system")
def bench_full_system(
        quick: Annotated[bool, typer.Option(help="the CI smoke manifest")] = False,
        manifest: Annotated[Path | None, typer.Option(help="a manifest file")] = None,
        out: Annotated[Path | None, typer.Option(help="results folder")] = None,
        workers: Annotated[int, typer.Option(help="processes (default: one per core)")] = 0,
        reuse: Annotated[Path | None, typer.Option(
            help="an earlier results folder: reuse its episodes of identical units (same code "
                 "and conditions)")] = None,
) -> None:
    """FRAME vs exhaustive inspection vs direct VLM control, scored, with the risk bound."""
    from app.benchmark.full_system import default_workers
    from app.benchmark.full_system import main as run_bench
    from app.benchmark.manifest import MANIFESTS, ManifestError

    path = manifest or MANIFESTS / ("quick.yaml" if quick else "default.yaml")
    folder = out or MANIFESTS / "results" / path.stem
    args = ["frame bench full-system"] + (["--quick"] if quick else []) + (
        [f"--manifest {manifest}"] if manifest else [])
    try:
        run_bench(path, folder, workers or default_workers(), " ".join(args), echo=typer.echo,
                  reuse=reuse)
    except (ManifestError, ValueError, OSError) as exc:
        raise typer.BadParameter(str(exc)) from None


def main() -> None:
    """Console-script entry point."""
    cli()

