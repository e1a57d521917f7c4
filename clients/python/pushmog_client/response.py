"""An answer of the service to what the caller gets: the body of a 2xx (JSON, or an image's
bytes), or the error that says why there is none."""

from __future__ import annotations

import json
from email.message import Message
from typing import Any, Collection, NamedTuple

from .errors import ClientError, UnexpectedResponse, problem_error
from .retry import parse_retry_after


class Answer(NamedTuple):
    status: int
    headers: Message
    body: bytes

    @property
    def content_type(self) -> str:
        return self.headers.get("Content-Type", "")

    @property
    def media_type(self) -> str:
        """The Content-Type without its parameters, in lower case."""
        return "".join(self.content_type.split(";", 1)[0].split()).lower()

    @property
    def succeeded(self) -> bool:
        return 200 <= self.status < 300

    def unexpected(self, why: str) -> UnexpectedResponse:
        return UnexpectedResponse(self.status, self.content_type, self.body, why)


def _refuse_constant(name: str) -> Any:
    # Python's json takes NaN and Infinity; JSON, and the C++ client, do not.
    raise ValueError(f"{name} is not JSON")


def _parsed(answer: Answer) -> Any:
    try:
        return json.loads(answer.body, parse_constant=_refuse_constant)
    # A deeply nested body (a hostile or broken peer's) exhausts the parser's recursion.
    except (ValueError, RecursionError) as error:
        raise answer.unexpected("the body is not JSON") from error


def _failure(answer: Answer) -> ClientError:
    # A non-2xx answer: the ProblemError its problem body says, else UnexpectedResponse.
    if answer.media_type != "application/problem+json":
        return answer.unexpected("an error answer without a problem body")
    body = _parsed(answer)
    if not isinstance(body, dict):
        return answer.unexpected("the problem body is not a JSON object")
    return problem_error(answer.status, body, parse_retry_after(answer.headers.get("Retry-After")),
                         answer.headers.get("X-Request-ID"))


def json_answer(answer: Answer) -> Any:
    """The body of a 2xx answer, which must be application/json. Raises a ProblemError for any
    other status with an application/problem+json object body, UnexpectedResponse otherwise."""
    if not answer.succeeded:
        raise _failure(answer)
    if answer.media_type != "application/json":
        raise answer.unexpected("a success answer must be JSON")
    return _parsed(answer)


def media_answer(answer: Answer, media_types: Collection[str]) -> bytes:
    """The body of a 2xx answer, which must be of one of `media_types` (such as image/png), as its
    bytes. Raises as json_answer does for any other status."""
    if not answer.succeeded:
        raise _failure(answer)
    if answer.media_type not in media_types:
        raise answer.unexpected(f"a success answer must be {' or '.join(media_types)}")
    return answer.body
