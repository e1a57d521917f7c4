#include "pushmog/sim/cell/fault_endpoint.hpp"

// Before httplib.h: a macro of its headers breaks Eigen's (pulled in by the cell).
#include "pushmog/sim/cell/simulated_cell.hpp"

#include <httplib.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

namespace pushmog::sim::cell {

namespace {

void reply(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump() + "\n", "application/json");
}

void error(httplib::Response& res, int status, const std::string& message) {
  reply(res, status, nlohmann::json{{"error", message}});
}

// Runs `action`, mapping the cell's exceptions to statuses.
template <typename Action>
void guarded(httplib::Response& res, Action&& action) {
  try {
    reply(res, 200, action());
  } catch (const UnknownFault& e) {
    error(res, 404, e.what());
  } catch (const FaultRefused& e) {
    error(res, 409, e.what());
  } catch (const nlohmann::json::exception& e) {
    error(res, 400, e.what());
  } catch (const std::invalid_argument& e) {
    error(res, 400, e.what());
  } catch (const std::exception& e) {
    error(res, 500, e.what());
  }
}

}  // namespace

struct ControlEndpoint::Impl {
  httplib::Server server;
  std::thread thread;
  int port = 0;
  bool stopped = false;
};

ControlEndpoint::ControlEndpoint(SimulatedCell& cell, const std::string& host, std::uint16_t port)
    : impl_(std::make_unique<Impl>()) {
  httplib::Server& svr = impl_->server;
  svr.new_task_queue = [] { return new httplib::ThreadPool(2); };
  svr.set_tcp_nodelay(true);
  svr.set_keep_alive_timeout(1);
  svr.set_read_timeout(2, 0);
  svr.set_write_timeout(2, 0);
  svr.set_payload_max_length(1 << 16);

  svr.Get("/faults", [&cell](const httplib::Request&, httplib::Response& res) {
    guarded(res, [&] { return cell.faults(); });
  });
  svr.Get("/state", [&cell](const httplib::Request&, httplib::Response& res) {
    guarded(res, [&] { return cell.state(); });
  });
  svr.Post(R"(/faults/([a-z0-9-]+))", [&cell](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      nlohmann::json params = nlohmann::json::object();
      if (!req.body.empty()) params = nlohmann::json::parse(req.body);
      if (!params.is_object()) throw std::invalid_argument("the body must be a JSON object");
      return cell.inject_fault(req.matches[1].str(), params);
    });
  });
  svr.Delete(R"(/faults/([a-z0-9-]+))", [&cell](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { return cell.clear_fault(req.matches[1].str()); });
  });
  svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) {
      res.set_content(nlohmann::json{{"error", "status " + std::to_string(res.status)}}.dump() + "\n",
                      "application/json");
    }
  });

  impl_->port = port == 0 ? svr.bind_to_any_port(host) : (svr.bind_to_port(host, port) ? port : -1);
  if (impl_->port <= 0) throw std::runtime_error("control endpoint: cannot bind " + host + ":" + std::to_string(port));
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
  for (int i = 0; i < 500 && !impl_->server.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

ControlEndpoint::~ControlEndpoint() { stop(); }

std::uint16_t ControlEndpoint::port() const { return static_cast<std::uint16_t>(impl_->port); }

void ControlEndpoint::stop() noexcept {
  if (impl_->stopped) return;
  impl_->stopped = true;
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

}  // namespace pushmog::sim::cell
