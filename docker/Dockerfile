# FRAME service image: the API and every worker role run from this one image, by the same `frame`
# commands as on a workstation (`frame serve ...`, `frame worker --role ROLE`, `frame keys ...`).
# Built from the repository root: docker compose -f docker/compose.yaml build
# (Not built on the development machine, which has no Docker engine.)
FROM python:3.11-slim-bookworm

# libgomp1: open3d's OpenMP runtime; libusb: the xArm SDK.
RUN apt-get update \
 && apt-get install -y --no-install-recommends libusb-1.0-0 libgomp1 \
 && rm -rf /var/lib/apt/lists/*

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1

RUN useradd --create-home --uid 10001 frame
WORKDIR /opt/frame
COPY pyproject.toml README.md alembic.ini ./
COPY app ./app
COPY migrations ./migrations
COPY specs ./specs
# Editable, so the shipped specs/ and migrations/ resolve beside the package.
RUN pip install --no-cache-dir -e .

# The data folder (blobs, the sim cell's world file) must exist and belong to `frame` before it
# is declared a volume, or a fresh named volume is created root-owned and unwritable.
RUN mkdir -p /var/lib/frame/blobs && chown -R frame:frame /var/lib/frame
USER frame
ENV FRAME_DATA_DIR=/var/lib/frame \
    FRAME_BLOB_DIR=/var/lib/frame/blobs \
    FRAME_LOG_FORMAT=json
VOLUME ["/var/lib/frame"]
EXPOSE 8000
# No HEALTHCHECK here: worker containers run the same image and serve no HTTP. The compose file
# gives the API its probe (/readyz; /healthz is the liveness endpoint).
CMD ["frame", "serve", "--host", "0.0.0.0", "--port", "8000"]
