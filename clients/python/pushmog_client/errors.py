"""What a Client call raises.

Every kind derives from ClientError, so that a caller who only needs "the call failed" catches one
type; the concrete type says whether the service answered. The error model is the C++ client's
(clients/cpp/include/pushmog/client/errors.hpp).
"""

from __future__ import annotations

from typing import Any, NamedTuple

PROBLEM_TYPES = "https://pushmog.dev/problems/"

# The first bad fields a one-line message names; the rest are counted.
_FIELDS_IN_MESSAGE = 3


def _one_line(text: str) -> str:
    # Messages go into log lines: a server text with a line break must not split one.
    return text.replace("\r", " ").replace("\n", " ")


class ClientError(Exception):
    """A call failed: no answer, a problem answer, or an answer the contract does not allow."""


class TransportError(ClientError):
    """No answer: the connection was refused or timed out, or it dropped before the answer was read.

    `error_name` uses cpp-httplib's names, as the C++ client does: "Connection" (refused,
    unresolvable), "ConnectionTimeout", "Write" (sending the request failed) or "Read" (no
    answer within the timeout, or the connection dropped while waiting for it).
    """

    def __init__(self, error_name: str, url: str) -> None:
        super().__init__(f"no answer from {url} ({error_name})")
        self.error_name = error_name
        self.url = url


class FieldError(NamedTuple):
    """One bad field of the request, as a problem's `errors` names it."""

    pointer: str  # RFC 6901; "" is the whole body
    message: str

    def __str__(self) -> str:
        return f"{self.pointer or '(body)'}: {self.message}"


def _string(body: dict[str, Any], name: str, fallback: str = "") -> str:
    value = body.get(name)
    return value if isinstance(value, str) else fallback


def _field_errors(body: dict[str, Any]) -> list[FieldError]:
    entries = body.get("errors")
    if not isinstance(entries, list):
        return []
    return [FieldError(_string(entry, "pointer"), _string(entry, "message"))
            for entry in entries if isinstance(entry, dict)]


class ProblemError(ClientError):
    """A non-2xx answer with an RFC 9457 problem body (application/problem+json).

    A problem of one of the service's own types is raised as the subclass for it (InvalidRequest,
    Unauthorized, ...); any other (`about:blank` from the HTTP layer, another server's) as a
    ProblemError. str() is one line: the status, the title, the detail and the first bad fields.
    """

    # The `type` URI the subclass stands for.
    problem_type: str | None = None

    def __init__(self, status: int, body: dict[str, Any], retry_after: int | None = None,
                 request_id: str | None = None) -> None:
        self.status = status
        self.body = body
        self.type = _string(body, "type", "about:blank")
        self.title = _string(body, "title")
        self.detail = _string(body, "detail")
        self.errors = _field_errors(body)
        # The body's id is the one the server logged; the header's stands in for a body without it.
        self.request_id = _string(body, "request_id") or request_id
        # Seconds, from the answer's Retry-After; None when it had none or gave an HTTP date.
        self.retry_after = retry_after
        message = self.headline
        if self.errors:
            named = "; ".join(str(error) for error in self.errors[:_FIELDS_IN_MESSAGE])
            more = len(self.errors) - _FIELDS_IN_MESSAGE
            message += f" [{named}{f'; and {more} more' if more > 0 else ''}]"
        super().__init__(_one_line(message))

    @property
    def headline(self) -> str:
        """The status, the title and the detail, without the bad fields."""
        text = f"HTTP {self.status} {self.title or '(no title)'}"
        return _one_line(f"{text}: {self.detail}" if self.detail else text)


class MalformedJson(ProblemError):
    """400: malformed or truncated JSON, nesting too deep, a body that is not an object."""
    problem_type = PROBLEM_TYPES + "malformed-json"


class InvalidImage(ProblemError):
    """400: an image or depth part that will not be decoded (`/image`, `/depth`)."""
    problem_type = PROBLEM_TYPES + "invalid-image"


class BadRequest(ProblemError):
    """400: not readable as HTTP/1.1, or broken multipart framing."""
    problem_type = PROBLEM_TYPES + "bad-request"


class Unauthorized(ProblemError):
    """401: the service has a bearer token and the request had none, or another one."""
    problem_type = PROBLEM_TYPES + "unauthorized"


class NotFound(ProblemError):
    """404: an unknown path."""
    problem_type = PROBLEM_TYPES + "not-found"


class MethodNotAllowed(ProblemError):
    """405: a known path, another method."""
    problem_type = PROBLEM_TYPES + "method-not-allowed"


class RequestTimeout(ProblemError):
    """408: the request did not all arrive within the service's --request-timeout."""
    problem_type = PROBLEM_TYPES + "request-timeout"


class PayloadTooLarge(ProblemError):
    """413: a body, an image or an image's dimensions over the service's limits."""
    problem_type = PROBLEM_TYPES + "payload-too-large"


class UnsupportedMediaType(ProblemError):
    """415: a Content-Type or content coding the route does not take."""
    problem_type = PROBLEM_TYPES + "unsupported-media-type"


class InvalidRequest(ProblemError):
    """422: well-formed JSON that is not a valid request; `errors` names every bad field."""
    problem_type = PROBLEM_TYPES + "invalid-request"


class Overloaded(ProblemError):
    """429: the service's --max-inflight requests are being worked on (retried)."""
    problem_type = PROBLEM_TYPES + "overloaded"


class InternalError(ProblemError):
    """500: a bug in the service; its log has the details under the request id."""
    problem_type = PROBLEM_TYPES + "internal"


class DeadlineExceeded(ProblemError):
    """503: the request's deadline_ms ran out before the answer was ready (retried)."""
    problem_type = PROBLEM_TYPES + "deadline-exceeded"


class Unavailable(ProblemError):
    """503: the replica is shutting down (retried: behind a load balancer another may answer)."""
    problem_type = PROBLEM_TYPES + "unavailable"


_BY_TYPE = {kind.problem_type: kind for kind in ProblemError.__subclasses__()}


def problem_error(status: int, body: dict[str, Any], retry_after: int | None = None,
                  request_id: str | None = None) -> ProblemError:
    """The ProblemError, of the subclass for its `type` when there is one, for a problem answer."""
    kind = _BY_TYPE.get(_string(body, "type"), ProblemError)
    return kind(status, body, retry_after, request_id)


class UnexpectedResponse(ClientError):
    """An answer the contract does not allow: a non-2xx without a problem body (a proxy's HTML
    page), a 2xx whose body is not JSON, a redirect."""

    def __init__(self, status: int, content_type: str, body: bytes, why: str) -> None:
        super().__init__(_one_line(
            f"unexpected answer: HTTP {status} ({content_type or 'no Content-Type'}): {why}"))
        self.status = status
        self.content_type = content_type
        self.body = body
