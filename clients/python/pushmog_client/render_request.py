"""What a POST /v1/render sends and which answers it takes: the body (a scene, with the plan to
draw when there is one), the query and the media types of the drawing."""

from __future__ import annotations

import json
import urllib.parse
from typing import Any, NamedTuple

from .request_body import with_deadline

PROBLEM_TYPE = "application/problem+json"

# The formats the service draws, by their query value.
MEDIA_TYPES = {"svg": "image/svg+xml", "png": "image/png"}


class RenderRequest(NamedTuple):
    target: str  # the path and query
    body: dict[str, Any]  # with the client's deadline written in
    media_types: tuple[str, ...]  # what a 2xx answer may be

    @property
    def accept(self) -> str:
        return ", ".join((*self.media_types, PROBLEM_TYPE))


def _body(plan_or_scene: dict[str, Any], scene: dict[str, Any] | None,
          deadline_ms: int | None) -> dict[str, Any]:
    if scene is not None:
        return with_deadline({**scene, "plan": plan_or_scene}, deadline_ms)
    perceived = plan_or_scene.get("perceived_scene") if isinstance(plan_or_scene, dict) else None
    if isinstance(perceived, dict) and "steps" in plan_or_scene:
        # An image's plan answer is drawn over its perceived scene, which is where the service
        # reads the deadline: the answer's own fields are the plan's.
        return {**plan_or_scene, "perceived_scene": with_deadline(perceived, deadline_ms)}
    return with_deadline(plan_or_scene, deadline_ms)


def render_request(plan_or_scene: dict[str, Any], scene: dict[str, Any] | None, format: str,
                   pixels_per_metre: float | None, deadline_ms: int | None) -> RenderRequest:
    """The request for a drawing of `plan_or_scene` (a scene request, or a /v1/plan answer with
    `perceived_scene`), or of the plan `plan_or_scene` over the scene request `scene`, with
    `deadline_ms` in the scene the service plans for unless it has one.

    `format` goes to the service as it is, which refuses one it does not draw: a format this
    client does not know may be drawn by a newer service, so its answer may be either drawing.
    Raises ValueError, before anything is sent, for a scene that is not an object, a format that
    is not a string and a pixels_per_metre that is not a finite number.
    """
    if scene is not None and not isinstance(scene, dict):
        raise ValueError("scene must be a JSON object: the scene request to draw the plan over")
    if not isinstance(format, str):
        raise ValueError("format must be a string such as svg or png")
    query = {"format": format}
    if pixels_per_metre is not None:
        if not isinstance(pixels_per_metre, (int, float)) or isinstance(pixels_per_metre, bool):
            raise ValueError("pixels_per_metre must be a number")
        try:
            query["pixels_per_metre"] = json.dumps(pixels_per_metre, allow_nan=False)
        except ValueError as error:
            raise ValueError("pixels_per_metre must be a finite number") from error
    media_types = (MEDIA_TYPES[format],) if format in MEDIA_TYPES else tuple(MEDIA_TYPES.values())
    return RenderRequest(f"/v1/render?{urllib.parse.urlencode(query)}", _body(plan_or_scene, scene, deadline_ms),
                         media_types)
