"""The composition root: settings in, wired ledger, blobs, catalogue, service and cell out.

The API app factory, every worker's main() and the tests call `bootstrap`; nothing connects to
anything at import time.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Literal

from pydantic import Field, SecretStr
from pydantic_settings import BaseSettings, SettingsConfigDict

from app.catalog import Catalog
from app.ledger import FileBlobStore, Ledger
from app.service import EpisodeService


class Settings(BaseSettings):
    """Service settings, from FRAME_* environment variables."""

    model_config = SettingsConfigDict(env_prefix="FRAME_", extra="ignore")
    data_dir: Path = Path(".frame")
    database_url: str | None = None
    blob_dir: Path | None = None
    lease_seconds: float = 15.0
    poll_seconds: float = 0.5
    sim_time_scale: float = 0.0      # sim actions take this fraction of their modelled duration
    vlm_base_url: str | None = None  # OpenAI-compatible API root of the `openai` model backend
    vlm_model: str = "gpt-4o-mini"
    vlm_api_key: SecretStr | None = None
    vlm_timeout_s: float = 30.0
    vlm_image_type: str = "image/jpeg"   # content type of the LOOK images sent to the VLM
    heartbeat_seconds: float = 5.0       # how often a worker refreshes its worker_heartbeats row
    # /readyz needs a live worker of each of these roles; "" checks none
    ready_roles: str = "robot,profiler,model,notifier"
    log_format: Literal["json", "text"] = "text"
    log_level: str = "INFO"
    public_base_url: str = "http://127.0.0.1:8000"  # how the MES reaches this API (report links)
    callback_timeout_s: float = 10.0       # one MES callback POST, connect to response
    callback_backoff_base_s: float = 2.0   # wait after the first failed delivery, doubling
    callback_backoff_max_s: float = 300.0  # longest wait between two delivery attempts
    callback_max_age_s: float = 86400.0    # give a callback up this long after its episode closed
    # the largest request body the API reads (413 beyond); at least the specification route's
    # own 2 MB document limit
    max_request_bytes: int = Field(default=4_000_000, ge=2_000_000)
    callback_allowed_hosts: str = ""       # comma list of callback hosts (*.suffix ok); "" = any
    callback_concurrency: int = 8          # deliveries one notifier keeps in flight
    cell_config: Path | None = None        # frame-cell/1 YAML choosing each device's backend
    # the grounder the model role runs: `embedded` (embedded-v2; POST /v1/work-orders refuses
    # an instruction it cannot account for, with a 422), `remote` (a VLM grounder held to the
    # embedded reading: the same case ends UNRESOLVED before any motion) or `union` (both,
    # their union taken and both recorded)
    grounder: Literal["embedded", "remote", "union"] = "embedded"

    @property
    def resolved_database_url(self) -> str:
        """The ledger URL; embedded SQLite in the data folder unless told otherwise."""
        return self.database_url or f"sqlite:///{self.data_dir.resolve() / 'ledger.sqlite'}"

    @property
    def resolved_blob_dir(self) -> Path:
        """Where content-addressed blobs live."""
        return self.blob_dir or self.data_dir / "blobs"

    @property
    def world_path(self) -> Path:
        """The simulated cell's shared physical state."""
        return self.data_dir / "sim-world.sqlite"


@dataclass
class Container:
    """Everything wired once per process."""

    settings: Settings

    @cached_property
    def ledger(self) -> Ledger:
        """The event store and command queue."""
        self.settings.data_dir.mkdir(parents=True, exist_ok=True)
        return Ledger(self.settings.resolved_database_url)

    @cached_property
    def blobs(self) -> FileBlobStore:
        """Content-addressed raw data (height maps, images)."""
        return FileBlobStore(self.settings.resolved_blob_dir)

    @cached_property
    def catalog(self) -> Catalog:
        """Specifications by revision."""
        return Catalog(self.ledger)

    @cached_property
    def service(self) -> EpisodeService:
        """The episode service."""
        return EpisodeService(self.ledger, self.blobs, self.catalog,
                              public_base_url=self.settings.public_base_url)

    def close(self) -> None:
        """Release connections."""
        if "ledger" in self.__dict__:
            self.ledger.dispose()


def bootstrap(settings: Settings | None = None) -> Container:
    """Build the container for this process."""
    return Container(settings or Settings())
