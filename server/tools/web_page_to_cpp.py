#!/usr/bin/python3
"""Compiles server/web/index.html into a C++ source defining std::string_view
pushmog::server::web_page() and web_page_security_policy() (server/src/web_page.hpp).

Usage: web_page_to_cpp.py INDEX_HTML OUTPUT_CPP

The policy allows the page's one inline <script> and one <style> by their SHA-256 hashes rather
than 'unsafe-inline': the page inlines SVG answers of /v1/render into its own document, and a hash
lets nothing but the page's own code run there (no event-handler attribute, no <script> or style
a drawing might carry). So the build fails when the page has more than one script or style, a
script with src, an event-handler or style attribute (the browser would refuse them), or a
reference to another origin (the page must work with no network beyond its own server).

Line ends are made LF first: the browser hashes the element's text after its parser has done so.
The page goes in as a char array initialiser, not a string literal, as api/tools/openapi_to_cpp.py
does (compilers cap string literals).
"""
import argparse
import base64
import hashlib
import os
import re
import sys

# The embedders' shared writer lives with the api's (the server depends on the api, not back).
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "api", "tools"))
from cpp_source import char_array, write_source  # noqa: E402

# connect-src 'self': the page calls its own server's API; everything else is refused.
POLICY = ("default-src 'none'; script-src {script}; style-src {style}; connect-src 'self'; img-src data:; "
          "base-uri 'none'; form-action 'none'; frame-ancestors 'none'")


# A comment, or a script or style element: one pass from left to right, so that a tag named in a
# comment is not taken for an element, nor a comment's opening inside a script for a comment.
COMMENT_OR_INLINE = re.compile(r"<!--.*?-->|<(script|style)\b([^>]*)>(.*?)</\1\s*>", re.DOTALL | re.IGNORECASE)


def inline_elements(page, tag):
    """The text of every <tag> element of the page (an attribute on it is refused)."""
    texts = []
    for found in COMMENT_OR_INLINE.finditer(page):
        if found[1] is None or found[1].lower() != tag:
            continue
        if found[2].strip():
            raise ValueError(f"<{tag}{found[2]}>: inline <{tag}> elements take no attributes")
        texts.append(found[3])
    return texts


def csp_hash(text):
    return "'sha256-" + base64.b64encode(hashlib.sha256(text.encode("utf-8")).digest()).decode("ascii") + "'"


def check_markup(page):
    """Refuses what the policy would block or what would reach another origin."""
    markup = COMMENT_OR_INLINE.sub("", page)
    tags = re.findall(r"<[a-zA-Z][^>]*>", markup)
    for tag in tags:
        if re.search(r"\son[a-z]+\s*=", tag, flags=re.IGNORECASE):
            raise ValueError(f"{tag}: an event-handler attribute (the policy refuses it; add a listener)")
        if re.search(r"\sstyle\s*=", tag, flags=re.IGNORECASE):
            raise ValueError(f"{tag}: a style attribute (the policy refuses it; use a class)")
        if re.search(r"\s(src|href|action)\s*=\s*[\"']?\s*(https?:|//)", tag, flags=re.IGNORECASE):
            raise ValueError(f"{tag}: a reference to another origin (the page must be self-contained)")
    if re.search(r"(url\(|@import)\s*[\"']?\s*(https?:|//)", page, flags=re.IGNORECASE):
        raise ValueError("the style loads from another origin (the page must be self-contained)")


def security_policy(page):
    scripts = inline_elements(page, "script")
    styles = inline_elements(page, "style")
    if len(scripts) != 1 or len(styles) != 1:
        raise ValueError(f"{len(scripts)} <script> and {len(styles)} <style> elements; the page has one of each")
    return POLICY.format(script=csp_hash(scripts[0]), style=csp_hash(styles[0]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("html_file")
    parser.add_argument("cpp_file")
    args = parser.parse_args()

    with open(args.html_file, encoding="utf-8", newline="") as f:
        page = f.read().replace("\r\n", "\n").replace("\r", "\n")
    try:
        check_markup(page)
        policy = security_policy(page)
    except ValueError as bad:
        sys.exit(f"{args.html_file}: {bad}")

    data = page.encode("utf-8")
    source = (
        "// Generated from server/web/index.html by server/tools/web_page_to_cpp.py: do not edit.\n"
        "#include \"web_page.hpp\"\n\n"
        "namespace pushmog::server {\n"
        "namespace {\n\n" + char_array("kWebPage", data, "UTF-8 HTML") + "\n"
        f"constexpr char kSecurityPolicy[] = \"{policy}\";\n\n"
        "}  // namespace\n\n"
        "std::string_view web_page() { return {kWebPage, sizeof kWebPage - 1}; }\n\n"
        "std::string_view web_page_security_policy() { return {kSecurityPolicy, sizeof kSecurityPolicy - 1}; }\n\n"
        "}  // namespace pushmog::server\n"
    )
    write_source(args.cpp_file, source)

if __name__ == "__main__":
    main()
