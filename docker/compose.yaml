# A production-like cell: PostgreSQL ledger, the API, and one worker per role.
# Blobs live on a shared volume; the simulated cell's world file too (backend: sim).
name: frame
services:
  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: frame
      POSTGRES_PASSWORD: frame
      POSTGRES_DB: frame
    volumes: [pgdata:/var/lib/postgresql/data]
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U frame -d frame"]
      interval: 2s
      retries: 30

  api:
    build: {context: .., dockerfile: docker/Dockerfile}
    command: ["serve", "--host", "0.0.0.0", "--port", "8000"]
    environment: &env
      FRAME_DATABASE_URL: postgresql+psycopg://frame:frame@postgres:5432/frame
      FRAME_DATA_DIR: /var/lib/frame
    volumes: [framedata:/var/lib/frame]
    ports: ["8000:8000"]
    depends_on: {postgres: {condition: service_healthy}}

  worker-robot:
    build: {context: .., dockerfile: docker/Dockerfile}
    command: ["worker", "--role", "robot", "--backend", "sim"]
    environment: *env
    volumes: [framedata:/var/lib/frame]
    depends_on: {api: {condition: service_started}}
    stop_grace_period: 30s

  worker-profiler:
    build: {context: .., dockerfile: docker/Dockerfile}
    command: ["worker", "--role", "profiler", "--backend", "sim"]
    environment: *env
    volumes: [framedata:/var/lib/frame]
    depends_on: {api: {condition: service_started}}
    stop_grace_period: 30s

  worker-model:
    build: {context: .., dockerfile: docker/Dockerfile}
    command: ["worker", "--role", "model", "--backend", "sim"]
    environment: *env
    volumes: [framedata:/var/lib/frame]
    depends_on: {api: {condition: service_started}}

volumes:
  pgdata: {}
  framedata: {}
