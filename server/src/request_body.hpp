// Reading a request body under the size limit. cpp-httplib 0.11.4 enforces
// set_payload_max_length only on a Content-Length body: a chunked body, or a gzip or brotli one
// (which it decodes), grows without bound. The routes with a body therefore read it through
// its content reader and count the decoded bytes themselves. Every body is read to its end, or
// to the limit, before anything is answered, so that the connection's next request starts
// where it should.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include <httplib.h>

#include "pushmog/server/problem.hpp"

namespace pushmog::server {

// Reads an application/json body into `body`; otherwise the problem to answer instead: 413
// over `max_bytes`, 415 for another content type or an encoding cpp-httplib cannot decode, 400
// for a body that cannot be read.
std::optional<Problem> read_json_body(const httplib::Request& req, const httplib::Response& res,
                                      const httplib::ContentReader& reader, std::size_t max_bytes, std::string& body);

// The 413 problem.
Problem too_large_problem(std::size_t max_bytes);

// Reads and drops a body that will not be used; the 413 problem when it is over `max_bytes`.
std::optional<Problem> drop_body(const httplib::Request& req, const httplib::Response& res,
                                 const httplib::ContentReader& reader, std::size_t max_bytes);

}  // namespace pushmog::server
