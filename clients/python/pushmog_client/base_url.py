"""The service's address, from a base URL: the C++ client's rules (parse_base_url in
clients/cpp/src/client_options.cpp), so that a URL one client takes the other takes too."""

from __future__ import annotations

import re
from typing import NamedTuple

_SCHEME = "http://"


class BaseUrl(NamedTuple):
    host: str
    port: int = 80


def parse_base_url(url: str) -> BaseUrl:
    """Parses `http://host[:port][/]`.

    Raises ValueError naming what is wrong: another scheme, an empty or unusable host, a port that
    is not a number in [1, 65535], or a path, query, fragment or user name (the service's routes
    are at its root).
    """

    def refuse(why: str) -> ValueError:
        return ValueError(f'base URL "{url}": {why}')

    if not url.startswith(_SCHEME):
        raise refuse("must start with http://" if "://" not in url else "only http:// is supported")
    rest = url[len(_SCHEME):].removesuffix("/")
    bad = re.search("[/?#@]", rest)
    if bad:
        raise refuse("user names are not supported" if bad.group() == "@"
                     else "must have no path, query or fragment")
    host, colon, port = rest.partition(":")
    if not host:
        raise refuse("the host is empty")
    if not re.fullmatch("[A-Za-z0-9.-]+", host):
        raise refuse("the host may hold only letters, digits, '.' and '-'")
    if not colon:
        return BaseUrl(host)
    if not re.fullmatch("[0-9]+", port) or not 1 <= int(port) <= 65535:
        raise refuse("the port must be a number from 1 to 65535")
    return BaseUrl(host, int(port))
