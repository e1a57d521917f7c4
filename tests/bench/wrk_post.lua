-- wrk script: POST the scene file named by the BODY_FILE environment variable to the URL.
local f = assert(io.open(os.getenv("BODY_FILE"), "rb"))
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"

-- wrk counts answers outside 2xx/3xx; print them, so a run that "succeeds" on errors shows it.
function done(summary, latency, requests)
  io.write(string.format("non-200 answers: %d\n", summary.errors.status))
end
