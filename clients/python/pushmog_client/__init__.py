"""pushmog_client: the Python client of the pushmog planning service (see README.md)."""

from .base_url import BaseUrl, parse_base_url
from .client import Client
from .errors import (
    BadRequest,
    ClientError,
    DeadlineExceeded,
    FieldError,
    InternalError,
    InvalidImage,
    InvalidRequest,
    MalformedJson,
    MethodNotAllowed,
    NotFound,
    Overloaded,
    PayloadTooLarge,
    ProblemError,
    RequestTimeout,
    TransportError,
    Unauthorized,
    Unavailable,
    UnexpectedResponse,
    UnsupportedMediaType,
)

__all__ = [
    "BadRequest", "BaseUrl", "Client", "ClientError", "DeadlineExceeded", "FieldError", "InternalError",
    "InvalidImage", "InvalidRequest", "MalformedJson", "MethodNotAllowed", "NotFound", "Overloaded",
    "PayloadTooLarge", "ProblemError", "RequestTimeout", "TransportError", "Unauthorized", "Unavailable",
    "UnexpectedResponse", "UnsupportedMediaType", "parse_base_url",
]
