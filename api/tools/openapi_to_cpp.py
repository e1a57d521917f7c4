#!/usr/bin/python3
"""Converts api/openapi.yaml to compact JSON inside a C++ source defining
std::string_view pushmog::api::openapi_json().

Usage: openapi_to_cpp.py OPENAPI_YAML OUTPUT_CPP [--version X.Y.Z]

The JSON goes in as a char array initialiser, not a string literal: compilers cap string
literals (MSVC at 64 KiB) and the document may outgrow that. Fails when the YAML holds
anything JSON cannot (dates, non-string keys, NaN), when it is not an OpenAPI 3.1 document,
or when its info.version differs from --version (the project's version).
"""
import argparse
import json
import math
import sys

import yaml

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from cpp_source import char_array, write_source  # noqa: E402


class JsonSafeLoader(yaml.SafeLoader):
    """SafeLoader that keeps timestamps as text (JSON has no dates)."""


# YAML 1.1 reads 2024-01-01 as a date; the document means text.
JsonSafeLoader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:timestamp"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}


def check_json_values(value, path="#"):
    """Raises ValueError naming the first value JSON cannot carry as the YAML means it."""
    if isinstance(value, dict):
        for key, item in value.items():
            if not isinstance(key, str):
                raise ValueError(f"{path}: key {key!r} is not a string (quote it in the YAML)")
            check_json_values(item, f"{path}/{key}")
    elif isinstance(value, list):
        for index, item in enumerate(value):
            check_json_values(item, f"{path}/{index}")
    elif isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{path}: {value} is not a JSON number")
    elif value is not None and not isinstance(value, (str, bool, int)):
        raise ValueError(f"{path}: {type(value).__name__} is not a JSON value")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("yaml_file")
    parser.add_argument("cpp_file")
    parser.add_argument("--version", help="the project's version; info.version must equal it")
    args = parser.parse_args()

    with open(args.yaml_file, encoding="utf-8") as f:
        document = yaml.load(f, Loader=JsonSafeLoader)
    try:
        check_json_values(document)
    except ValueError as bad:
        sys.exit(f"{args.yaml_file}: {bad}")
    if not isinstance(document, dict) or not str(document.get("openapi", "")).startswith("3.1."):
        sys.exit(f"{args.yaml_file}: not an OpenAPI 3.1 document")
    version = document.get("info", {}).get("version")
    if args.version and version != args.version:
        sys.exit(f"{args.yaml_file}: info.version is {version!r}, the project's version is {args.version!r}")

    text = json.dumps(document, ensure_ascii=True, separators=(",", ":"), allow_nan=False)
    data = text.encode("ascii")
    source = (
        "// Generated from api/openapi.yaml by api/tools/openapi_to_cpp.py: do not edit.\n"
        "#include \"pushmog/api/openapi.hpp\"\n\n"
        "namespace pushmog::api {\n"
        "namespace {\n\n" + char_array("kOpenApiJson", data, "JSON") + "\n"
        "}  // namespace\n\n"
        "std::string_view openapi_json() { return {kOpenApiJson, sizeof kOpenApiJson - 1}; }\n\n"
        "}  // namespace pushmog::api\n"
    )
    write_source(args.cpp_file, source)

if __name__ == "__main__":
    main()
