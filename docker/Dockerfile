# FRAME service image: the API and every worker role run from this one image.
# (Not built on the development machine, which has no Docker engine.)
FROM python:3.11-slim-bookworm

RUN apt-get update \
 && apt-get install -y --no-install-recommends libusb-1.0-0 libgomp1 \
 && rm -rf /var/lib/apt/lists/*

RUN useradd --create-home --uid 10001 frame
WORKDIR /opt/frame
COPY pyproject.toml README.md alembic.ini ./
COPY app ./app
COPY migrations ./migrations
COPY specs ./specs
# Editable, so the shipped specs/ and migrations/ resolve beside the package.
RUN pip install --no-cache-dir -e .

USER frame
ENV FRAME_DATA_DIR=/var/lib/frame
VOLUME ["/var/lib/frame"]
EXPOSE 8000
ENTRYPOINT ["frame"]
CMD ["serve", "--host", "0.0.0.0", "--port", "8000"]
