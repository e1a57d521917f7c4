"""An answer of the service to what the caller gets: the JSON of a 2xx, or the error that says
why there is none."""

from __future__ import annotations

import json
from email.message import Message
from typing import Any, NamedTuple

from .errors import UnexpectedResponse, problem_error
from .retry import parse_retry_after


class Answer(NamedTuple):
    status: int
    headers: Message
    body: bytes


def _media_type(content_type: str) -> str:
    return "".join(content_type.split(";", 1)[0].split()).lower()


def _refuse_constant(name: str) -> Any:
    # Python's json takes NaN and Infinity; JSON, and the C++ client, do not.
    raise ValueError(f"{name} is not JSON")


def json_answer(answer: Answer) -> Any:
    """The body of a 2xx answer, which must be application/json. Raises a ProblemError for any
    other status with an application/problem+json object body, UnexpectedResponse otherwise."""
    content_type = answer.headers.get("Content-Type", "")
    media_type = _media_type(content_type)
    success = 200 <= answer.status < 300

    def unexpected(why: str) -> UnexpectedResponse:
        return UnexpectedResponse(answer.status, content_type, answer.body, why)

    if success and media_type != "application/json":
        raise unexpected("a success answer must be JSON")
    if not success and media_type != "application/problem+json":
        raise unexpected("an error answer without a problem body")
    try:
        body = json.loads(answer.body, parse_constant=_refuse_constant)
    # A deeply nested body (a hostile or broken peer's) exhausts the parser's recursion.
    except (ValueError, RecursionError) as error:
        raise unexpected("the body is not JSON") from error
    if success:
        return body
    if not isinstance(body, dict):
        raise unexpected("the problem body is not a JSON object")
    raise problem_error(answer.status, body, parse_retry_after(answer.headers.get("Retry-After")),
                        answer.headers.get("X-Request-ID"))
