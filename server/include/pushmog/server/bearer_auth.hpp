// Bearer-token authentication (RFC 6750): whether a request's Authorization header carries the
// service's token, compared so that the time taken does not tell an attacker how much of a
// guess was right.
#pragma once

#include <string_view>

namespace pushmog::server {

// Whether `presented` equals `expected`, in a time that depends on the length of `presented`
// only: every byte is compared, whatever the first difference, and a length difference does
// not end the loop early. The time is the client's own length, so it says nothing of the
// token's.
bool constant_time_equal(std::string_view presented, std::string_view expected);

// Whether `authorization` (the header's value) is `Bearer <token>`: the scheme in any case, as
// RFC 9110 has it, then spaces, then exactly the token.
bool bearer_matches(std::string_view authorization, std::string_view token);

}  // namespace pushmog::server
