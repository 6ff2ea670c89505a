# A production-like cell: the PostgreSQL ledger, the API, and one worker per role
# (robot, profiler, model on the simulated cell's `sim` backend; notifier for MES callbacks).
# All FRAME containers run one image and share one volume: blobs (height maps, images) are
# written by workers and read by the API, and the sim cell's world file lives there too.
# Every process migrates the schema on start (serialized by an advisory lock), so the order in
# which they start does not matter once PostgreSQL is up.
#
#   docker compose -f docker/compose.yaml up -d --build --wait
#   docker compose -f docker/compose.yaml run --rm api frame keys create --role admin --label ops
name: frame

x-frame: &frame
  build: {context: .., dockerfile: docker/Dockerfile}
  image: frame-service:local
  environment: &env
    FRAME_DATABASE_URL: postgresql+psycopg://frame:frame@postgres:5432/frame
    FRAME_DATA_DIR: /var/lib/frame
    FRAME_BLOB_DIR: /var/lib/frame/blobs
    FRAME_LOG_FORMAT: json
    FRAME_HEARTBEAT_SECONDS: "5"
    FRAME_PUBLIC_BASE_URL: http://localhost:8000   # how the MES reaches the API (report links)
  volumes: [framedata:/var/lib/frame]
  depends_on: {postgres: {condition: service_healthy}}
  restart: unless-stopped
  # A worker finishes the command it holds on SIGTERM; give a slow action time to end.
  stop_grace_period: 30s

services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: frame
      POSTGRES_PASSWORD: frame
      POSTGRES_DB: frame
    volumes: [pgdata:/var/lib/postgresql/data]
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U frame -d frame"]
      interval: 2s
      retries: 30
    restart: unless-stopped

  api:
    <<: *frame
    command: ["frame", "serve", "--host", "0.0.0.0", "--port", "8000"]
    environment:
      <<: *env
      # Roles /readyz requires a heartbeating worker of (every worker process heartbeats).
      FRAME_READY_ROLES: robot,profiler,model,notifier
    ports: ["8000:8000"]
    # Healthy = ready: database answering, schema at this image's migration head, a live worker
    # of every role above. (/healthz is plain liveness: the process and its ledger answer.)
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request as u; u.urlopen('http://127.0.0.1:8000/readyz', timeout=4)"]
      interval: 10s
      timeout: 5s
      start_period: 60s
      retries: 3

  worker-robot:
    <<: *frame
    command: ["frame", "worker", "--role", "robot"]

  worker-profiler:
    <<: *frame
    command: ["frame", "worker", "--role", "profiler"]

  worker-model:
    <<: *frame
    command: ["frame", "worker", "--role", "model"]

  worker-notifier:
    <<: *frame
    command: ["frame", "worker", "--role", "notifier"]

volumes:
  pgdata: {}
  framedata: {}
