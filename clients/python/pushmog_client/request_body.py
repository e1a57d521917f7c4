"""The bodies a call sends: JSON with the client's deadline filled in, and an image request's
multipart/form-data parts."""

from __future__ import annotations

import json
import uuid
from typing import Any, NamedTuple

JSON_TYPE = "application/json"


def with_deadline(body: Any, deadline_ms: int | None) -> Any:
    """The body with `deadline_ms` added when a deadline is given and the body (an object) has
    none of its own."""
    if deadline_ms is not None and isinstance(body, dict) and "deadline_ms" not in body:
        return {**body, "deadline_ms": deadline_ms}
    return body


def json_text(body: Any, deadline_ms: int | None) -> bytes:
    """The body as JSON, with_deadline. Raises ValueError for NaN or an infinity, which JSON
    cannot carry, before anything is sent."""
    return json.dumps(with_deadline(body, deadline_ms), allow_nan=False, separators=(",", ":")).encode()


class _Part(NamedTuple):
    name: str
    filename: str | None
    content_type: str
    data: bytes


def _image_type(image: bytes) -> tuple[str, str]:
    # The service reads the format from the bytes; the part's media type only has to be one it
    # takes, so it follows the bytes too: JPEG's start-of-image marker, else PNG.
    return ("image/jpeg", "image.jpg") if image.startswith(b"\xff\xd8\xff") else ("image/png", "image.png")


def image_parts(image: bytes, depth: bytes | None, request: dict[str, Any] | None,
                deadline_ms: int | None) -> tuple[str, bytes]:
    """The Content-Type and body of an image request: the part `image`, then `depth` and
    `request` when there are any (a `request` part is sent for a deadline alone)."""
    media_type, filename = _image_type(image)
    parts = [_Part("image", filename, media_type, image)]
    if depth is not None:
        parts.append(_Part("depth", "depth.png", "image/png", depth))
    if request is not None or deadline_ms is not None:
        parts.append(_Part("request", None, JSON_TYPE, json_text(request or {}, deadline_ms)))
    # 128 random bits: a boundary that turns up inside an image is not worth scanning for.
    boundary = "pushmog-" + uuid.uuid4().hex
    body = bytearray()
    for part in parts:
        disposition = f'form-data; name="{part.name}"'
        if part.filename:
            disposition += f'; filename="{part.filename}"'
        body += (f"--{boundary}\r\nContent-Disposition: {disposition}\r\n"
                 f"Content-Type: {part.content_type}\r\n\r\n").encode()
        body += part.data + b"\r\n"
    body += f"--{boundary}--\r\n".encode()
    return f"multipart/form-data; boundary={boundary}", bytes(body)
