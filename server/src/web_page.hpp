// The planner's browser page (server/web/index.html), compiled in at build time by
// server/tools/web_page_to_cpp.py, and the Content-Security-Policy it is served with.
#pragma once

#include <string_view>

namespace pushmog::server {

// The page: UTF-8 HTML, with its script and style inline.
std::string_view web_page();

// Lets the page's own inline script and style run, by their SHA-256 hashes, and its calls reach
// its own server; nothing else. A hash rather than 'unsafe-inline' because the page inlines SVG
// answers into its document: nothing a drawing carries may run.
std::string_view web_page_security_policy();

}  // namespace pushmog::server
