"""A ceiling on request bodies: bigger ones are refused with 413 problem+json before they fill
memory.

Neither uvicorn nor FastAPI bounds a request body; a handler's `await request.body()` would buffer
whatever a client sends. `BodySizeLimit` is a pure ASGI middleware, outermost in the stack, so it
sees the bytes before any handler does:

- a declared `Content-Length` over the limit is answered 413 at once, and the app never runs;
- an undeclared (chunked) or understated body is counted as it arrives; the chunk that crosses the
  limit makes `receive` raise instead of returning it. Whatever the app then answers (a 400 from
  body parsing, a 500 from the catch-all handler) is dropped, and the client gets the 413. If the
  app had already begun its answer before the limit was crossed, that answer stands and the
  connection is cut short by the exception.

The 413 is built by `problems.problem_response`, so it reads like every other error of the API.
"""

from __future__ import annotations

from starlette.requests import Request
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app.api.problems import Problem, problem_response


class BodyTooLarge(Exception):
    """Raised from `receive` once a request body has passed the limit."""


class BodySizeLimit:
    """ASGI middleware refusing HTTP request bodies longer than `max_bytes` with 413."""

    def __init__(self, app: ASGIApp, max_bytes: int) -> None:
        if max_bytes < 0:
            raise ValueError(f"max_bytes must be >= 0, got {max_bytes}")
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass the request on, counting its body; answer 413 once it is too long."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = _content_length(scope)
        if declared is not None and declared > self.max_bytes:
            await self._refuse(scope, receive, send)
            return
        received = 0
        tripped = False
        started = False

        async def counting_receive() -> Message:
            nonlocal received, tripped
            if tripped:
                raise BodyTooLarge
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.max_bytes:
                    tripped = True
                    raise BodyTooLarge
            return message

        async def guarded_send(message: Message) -> None:
            nonlocal started
            if tripped and not started:
                return              # the app's answer to a body it never got: the 413 replaces it
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, counting_receive, guarded_send)
        except Exception:
            if not tripped or started:
                raise
        if tripped and not started:
            await self._refuse(scope, receive, send)

    async def _refuse(self, scope: Scope, receive: Receive, send: Send) -> None:
        response = problem_response(Request(scope), Problem(
            413, "too-large", "Request body too large",
            f"request bodies are limited to {self.max_bytes} bytes",
            headers={"Connection": "close"}))
        await response(scope, receive, send)


def _content_length(scope: Scope) -> int | None:
    """The declared body length, or None if absent or unreadable (the count still applies)."""
    for name, value in scope.get("headers", ()):
        if name == b"content-length":
            try:
                return int(value)
            except ValueError:
                return None
    return None
