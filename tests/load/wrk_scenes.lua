-- wrk script of the load tests (soak.sh, scale_out.sh): POSTs the scenes SCENE_DIR/scene-1.json ..
-- scene-SCENE_COUNT.json in turn, each with the X-Request-ID "scene-K" that the server echoes, so
-- that an answer names the scene it answers whichever connection carried it. Counts the answers
-- by status in every thread, and writes the body of every SAMPLE_EVERY-th answer of a thread
-- (0: none), when it is a 200, to SAMPLE_DIR/t<thread>-<n>.scene-K.json, for the caller to
-- compare with the scene's single-request answer.
-- done() prints one "wrk-result" line and one "wrk-status CODE COUNT" line per status seen.

local threads = {}

function setup(thread)
  thread:set("id", #threads + 1)
  table.insert(threads, thread)
end

local requests = {}
local sample_every, sample_dir
local answered = 0
statuses = {}

function init(args)
  local count = tonumber(os.getenv("SCENE_COUNT"))
  local dir = os.getenv("SCENE_DIR")
  for k = 1, count do
    local f = assert(io.open(string.format("%s/scene-%d.json", dir, k), "rb"))
    local body = f:read("*a")
    f:close()
    -- Built once: a request per call would spend on the load generator CPU the server needs.
    requests[k] = wrk.format("POST", nil,
      { ["Host"] = wrk.headers["Host"], ["Content-Type"] = "application/json",
        ["X-Request-ID"] = "scene-" .. k }, body)
  end
  sample_every = tonumber(os.getenv("SAMPLE_EVERY"))
  sample_dir = os.getenv("SAMPLE_DIR")
end

local sent = 0

function request()
  sent = sent + 1
  return requests[(sent - 1) % #requests + 1]
end

local function request_id(headers)
  for name, value in pairs(headers) do
    if string.lower(name) == "x-request-id" then return value end
  end
  return "none"
end

function response(status, headers, body)
  answered = answered + 1
  local key = tostring(status)
  statuses[key] = (statuses[key] or 0) + 1
  if status == 200 and sample_every > 0 and answered % sample_every == 0 then
    local name = string.format("%s/t%d-%d.%s.json", sample_dir, id, answered, request_id(headers))
    local f = assert(io.open(name, "wb"))
    f:write(body)
    f:close()
  end
end

function done(summary, latency, _)
  local e = summary.errors
  io.write(string.format(
    "wrk-result requests=%d duration_us=%d connect=%d read=%d write=%d timeout=%d p50_us=%d p99_us=%d\n",
    summary.requests, summary.duration, e.connect, e.read, e.write, e.timeout,
    latency:percentile(50), latency:percentile(99)))
  local total = {}
  for _, thread in ipairs(threads) do
    for code, n in pairs(thread:get("statuses")) do total[code] = (total[code] or 0) + n end
  end
  for code, n in pairs(total) do io.write(string.format("wrk-status %s %d\n", code, n)) end
end
