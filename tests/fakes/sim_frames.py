"""What a simulated camera "sees", carried in the pixels of a real colour frame.

The simulated cell's LOOK observation is a small JSON document (which slots of the part are in
view, with their regions' appearance signatures). Through a real cell's path that document has
to survive the RealSense pipeline, the robot worker's PNG encoding, the blob store and the
VLM request's base64 data URL; so the fakes write it into the frame's pixels, losslessly, and
the fake VLM reads it back from the PNG it is sent.

Layout: the first bytes of the row-major RGB buffer are MAGIC, the payload length (u32,
big-endian) and the payload; every other pixel is a neutral grey. A frame without MAGIC (a real
image, or a frame grabbed while the arm was moving) decodes to None.
"""

from __future__ import annotations

import struct

import numpy as np

MAGIC = b"FRAME-SIM-OBS/1\n"
GREY = 128


def encode_observation(payload: bytes, width: int, height: int) -> np.ndarray:
    """An (height, width, 3) uint8 RGB frame carrying `payload`."""
    data = MAGIC + struct.pack(">I", len(payload)) + payload
    capacity = width * height * 3
    if len(data) > capacity:
        raise ValueError(f"a {width}x{height} frame holds {capacity} bytes, not {len(data)}")
    flat = np.full(capacity, GREY, dtype=np.uint8)
    flat[:len(data)] = np.frombuffer(data, dtype=np.uint8)
    return flat.reshape(height, width, 3)


def decode_observation(rgb: np.ndarray) -> bytes | None:
    """The payload an `encode_observation` frame carries, or None if it carries none."""
    flat = np.ascontiguousarray(rgb, dtype=np.uint8).reshape(-1).tobytes()
    head = len(MAGIC) + 4
    if len(flat) < head or not flat.startswith(MAGIC):
        return None
    (length,) = struct.unpack(">I", flat[len(MAGIC):head])
    if head + length > len(flat):
        return None
    return flat[head:head + length]


def decode_png_observation(png: bytes) -> bytes | None:
    """The payload carried by a PNG of an `encode_observation` frame (None if none)."""
    import cv2

    bgr = cv2.imdecode(np.frombuffer(png, dtype=np.uint8), cv2.IMREAD_COLOR)
    if bgr is None:
        return None
    return decode_observation(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
