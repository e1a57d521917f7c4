"""The Python client of pushmog-server: typed calls over its HTTP/JSON routes, with request ids,
retries and RFC 9457 problems as exceptions, as the C++ client has them (see README.md)."""

from __future__ import annotations

import http.client
import uuid
from time import sleep
from typing import Any

from .base_url import parse_base_url
from .errors import TransportError
from .render_request import render_request
from .request_body import JSON_TYPE, image_parts, json_text
from .response import Answer, json_answer, media_answer
from .retry import is_retryable_status, parse_retry_after, retry_delay

# The service's own range for deadline_ms.
_MAX_DEADLINE_MS = 600000


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _require_positive(value: Any, name: str) -> None:
    if not _is_number(value) or value <= 0:
        raise ValueError(f"{name} must be a positive number of seconds")


class Client:
    """Calls to one pushmog-server.

    Every call sends one X-Request-ID, the same on each of its retries, and raises TransportError,
    a ProblemError or UnexpectedResponse once its attempts are used up. Not thread-safe: the id
    and attempt count of the last call are state of the client; give each thread a client of its
    own (they are cheap: no connection is kept between calls, because an idle kept-alive
    connection holds one of the service's worker threads).
    """

    def __init__(self, base_url: str = "http://127.0.0.1:8080", token: str | None = None, *,
                 connect_timeout: float = 2.0, timeout: float = 30.0, retries: int = 2,
                 backoff: float = 0.1, max_backoff: float = 2.0,
                 deadline_ms: int | None = None) -> None:
        """Raises ValueError naming the bad argument, before anything is sent.

        `timeout` bounds each socket read and write (a plan of a large scene or a perception takes
        a while). `retries` are attempts after the first, on a TransportError and on a 503 or 429
        answer; the wait before the first retry is `backoff` seconds, doubling for each further
        one up to `max_backoff`, which also caps the wait a Retry-After asks for. `token` is sent
        as `Authorization: Bearer <token>`. `deadline_ms` is sent as the request's `deadline_ms`
        where the request does not give its own: the service answers 503 deadline-exceeded rather
        than run past it.
        """
        self._url = parse_base_url(base_url)
        _require_positive(connect_timeout, "connect_timeout")
        _require_positive(timeout, "timeout")
        if not isinstance(retries, int) or isinstance(retries, bool) or retries < 0:
            raise ValueError("retries must be a whole number, not negative")
        if not _is_number(backoff) or backoff < 0:
            raise ValueError("backoff must be a number of seconds, not negative")
        if not _is_number(max_backoff) or max_backoff < backoff:
            raise ValueError("max_backoff must not be below backoff")
        if deadline_ms is not None and (not isinstance(deadline_ms, int) or isinstance(deadline_ms, bool)
                                        or not 1 <= deadline_ms <= _MAX_DEADLINE_MS):
            raise ValueError("deadline_ms must be a whole number from 1 to 600000 "
                             "(the service's range for deadline_ms)")
        if token is not None:
            if not isinstance(token, str) or not token:
                raise ValueError("token is empty")
            # A control character would end the Authorization header and start another.
            if any(not 0x21 <= ord(c) <= 0x7e for c in token):
                raise ValueError("token may hold only visible ASCII characters")
        self._origin = f"http://{self._url.host}:{self._url.port}"
        self._token = token
        self._connect_timeout = connect_timeout
        self._timeout = timeout
        self._retries = retries
        self._backoff = backoff
        self._max_backoff = max_backoff
        self._deadline_ms = deadline_ms
        self._last_request_id: str | None = None
        self._last_attempts = 0

    @property
    def last_request_id(self) -> str | None:
        """The X-Request-ID of the last call (None before the first), to find it in the
        service's log."""
        return self._last_request_id

    @property
    def last_attempts(self) -> int:
        """How many attempts the last call made, retries included."""
        return self._last_attempts

    def plan(self, scene: dict[str, Any]) -> dict[str, Any]:
        """POST /v1/plan of a scene request: the plan."""
        return self.post("/v1/plan", scene)

    def clusters(self, scene: dict[str, Any]) -> dict[str, Any]:
        """POST /v1/clusters: the clusters of the scene's policy."""
        return self.post("/v1/clusters", scene)

    def pushes(self, scene: dict[str, Any]) -> dict[str, Any]:
        """POST /v1/pushes: the fork pushes for the scene's clusters."""
        return self.post("/v1/pushes", scene)

    def grasps(self, scene: dict[str, Any]) -> dict[str, Any]:
        """POST /v1/grasps of a scene request with `clusters` (lists of object ids): their grasps."""
        return self.post("/v1/grasps", scene)

    def post(self, path: str, body: dict[str, Any]) -> Any:
        """POST of a JSON body to any route: its answer."""
        if not path.startswith("/"):
            raise ValueError(f'path "{path}" must start with /')
        return json_answer(self._exchange("POST", path, json_text(body, self._deadline_ms), JSON_TYPE))

    def perceive(self, image: bytes, depth: bytes | None = None,
                 request: dict[str, Any] | None = None) -> dict[str, Any]:
        """POST /v1/perceive: the perceived scene, in the form of a scene request.

        `image` is the PNG or JPEG's bytes, `depth` an aligned 16-bit PNG's, `request` the JSON
        part (calibration, perception, workspace and planning options).
        """
        return self._post_image("/v1/perceive", image, depth, request)

    def plan_image(self, image: bytes, depth: bytes | None = None,
                   request: dict[str, Any] | None = None) -> dict[str, Any]:
        """POST /v1/plan of an image (as perceive()): the plan, with the perceived scene as
        `perceived_scene`."""
        return self._post_image("/v1/plan", image, depth, request)

    def render(self, plan_or_scene: dict[str, Any], scene: dict[str, Any] | None = None,
               format: str = "svg", pixels_per_metre: float | None = None) -> bytes:
        """POST /v1/render: a drawing of a plan, the SVG's text as UTF-8 bytes or the PNG's bytes.

        `plan_or_scene` is a scene request (the service plans it and draws that plan) or a plan
        answer of an image (drawn over its `perceived_scene`); with `scene`, a plan, drawn as it
        is over the scene request `scene`. `format` is "svg" or "png"; `pixels_per_metre` (SVG
        user units and PNG pixels per table metre) is the service's default when None.
        """
        request = render_request(plan_or_scene, scene, format, pixels_per_metre, self._deadline_ms)
        # The body has the deadline already, where the service reads it.
        answer = self._exchange("POST", request.target, json_text(request.body, None), JSON_TYPE,
                                accept=request.accept)
        return media_answer(answer, request.media_types)

    def ready(self) -> bool:
        """GET /readyz answered 200. Any other answer (503 while the replica shuts down) is False
        and is not retried; a TransportError still raises."""
        return self._exchange("GET", "/readyz", retry_statuses=False).status == 200

    def live(self) -> bool:
        """GET /livez answered 200, as ready()."""
        return self._exchange("GET", "/livez", retry_statuses=False).status == 200

    def version(self) -> dict[str, Any]:
        """GET /v1/version."""
        return json_answer(self._exchange("GET", "/v1/version"))

    def _post_image(self, path: str, image: bytes, depth: bytes | None,
                    request: dict[str, Any] | None) -> dict[str, Any]:
        content_type, body = image_parts(image, depth, request, self._deadline_ms)
        return json_answer(self._exchange("POST", path, body, content_type))

    def _exchange(self, method: str, path: str, body: bytes | None = None,
                  content_type: str | None = None, retry_statuses: bool = True,
                  accept: str = JSON_TYPE) -> Answer:
        # One call: attempts until an answer that is not retried, or until the retries are used
        # up. With `retry_statuses` false only transport failures are retried.
        self._last_request_id = uuid.uuid4().hex
        self._last_attempts = 0
        headers = {"X-Request-ID": self._last_request_id, "Accept": accept,
                   # An idle kept-alive connection would hold a server worker thread.
                   "Connection": "close"}
        if self._token is not None:
            headers["Authorization"] = f"Bearer {self._token}"
        if content_type is not None:
            headers["Content-Type"] = content_type
        retry_after = None
        retry = 0
        while True:
            self._last_attempts += 1
            may_retry = retry < self._retries
            try:
                answer = self._attempt(method, path, body, headers)
            except TransportError:
                if not may_retry:
                    raise
                retry_after = None
            else:
                if not (retry_statuses and may_retry and is_retryable_status(answer.status)):
                    return answer
                retry_after = parse_retry_after(answer.headers.get("Retry-After"))
            retry += 1
            sleep(retry_delay(retry, retry_after, self._backoff, self._max_backoff))

    def _attempt(self, method: str, path: str, body: bytes | None, headers: dict[str, str]) -> Answer:
        url = self._origin + path
        connection = http.client.HTTPConnection(self._url.host, self._url.port, timeout=self._connect_timeout)
        try:
            try:
                connection.connect()
            except TimeoutError as error:
                raise TransportError("ConnectionTimeout", url) from error
            except OSError as error:
                raise TransportError("Connection", url) from error
            connection.sock.settimeout(self._timeout)
            try:
                connection.request(method, path, body=body, headers=headers)
            except OSError as error:
                raise TransportError("Write", url) from error
            try:
                response = connection.getresponse()
                return Answer(response.status, response.headers, response.read())
            except (OSError, http.client.HTTPException) as error:
                raise TransportError("Read", url) from error
        finally:
            connection.close()
