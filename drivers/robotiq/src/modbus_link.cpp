#include "modbus_link.hpp"

#include <cerrno>
#include <cstdio>
#include <thread>
#include <type_traits>
#include <utility>
#include <variant>

namespace pushmog::drivers::robotiq {

namespace {

std::string hex16(std::uint16_t value) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%04X", static_cast<unsigned>(value));
  return text;
}

struct Context {
  modbus_t* ctx;
  std::string peer;
};

Context new_context(const GripperLink& link) {
  return std::visit(
      [](const auto& l) -> Context {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, SerialLink>) {
          return {modbus_new_rtu(l.device.c_str(), l.baud, l.parity, l.data_bits, l.stop_bits), l.device};
        } else {
          const std::string service = std::to_string(l.port);
          return {modbus_new_tcp_pi(l.host.c_str(), service.c_str()), l.host + ":" + service};
        }
      },
      link);
}

}  // namespace

ModbusLink::ModbusLink(const GripperLink& link, int slave_id, std::chrono::milliseconds response_timeout,
                       std::chrono::milliseconds request_interval)
    : request_interval_(request_interval) {
  Context context = new_context(link);
  peer_ = std::move(context.peer);
  if (context.ctx == nullptr) throw CommunicationError("create a Modbus context for " + peer_, errno);
  ctx_ = context.ctx;
  try {
    const auto ms = response_timeout.count();
    if (modbus_set_slave(ctx_, slave_id) == -1) fail("set slave id " + std::to_string(slave_id), errno);
    if (modbus_set_response_timeout(ctx_, static_cast<std::uint32_t>(ms / 1000),
                                    static_cast<std::uint32_t>((ms % 1000) * 1000)) == -1) {
      fail("set the response timeout", errno);
    }
    if (modbus_connect(ctx_) == -1) fail("connect to " + peer_, errno);
    // Bytes left in the line by an earlier session would be read as the first answer.
    if (modbus_flush(ctx_) == -1) fail("flush " + peer_, errno);
  } catch (...) {
    // A failed modbus_connect leaves nothing open; the context itself is all there is to free.
    modbus_free(ctx_);
    throw;
  }
}

ModbusLink::~ModbusLink() {
  if (ctx_ == nullptr) return;
  modbus_close(ctx_);
  modbus_free(ctx_);
}

void ModbusLink::fail(const std::string& operation, int error_number) {
  flush_pending_ = true;
  if (error_number == ETIMEDOUT) throw ResponseTimeout(operation + " (no answer)", error_number);
  throw CommunicationError(operation, error_number);
}

void ModbusLink::before_request() {
  // An answer that arrived after its request timed out would be taken for the next one's.
  if (flush_pending_) {
    if (modbus_flush(ctx_) == -1) fail("flush " + peer_, errno);
    flush_pending_ = false;
  }
  const auto now = std::chrono::steady_clock::now();
  if (last_request_ && now < *last_request_ + request_interval_) {
    std::this_thread::sleep_until(*last_request_ + request_interval_);
  }
  last_request_ = std::chrono::steady_clock::now();
}

void ModbusLink::write_registers(std::uint16_t address, std::span<const std::uint16_t> words) {
  before_request();
  const int count = static_cast<int>(words.size());
  if (modbus_write_registers(ctx_, address, count, words.data()) != count) {
    fail("write " + std::to_string(count) + " registers at " + hex16(address) + " on " + peer_, errno);
  }
}

void ModbusLink::read_registers(StatusFunction function, std::uint16_t address, std::span<std::uint16_t> words) {
  before_request();
  const int count = static_cast<int>(words.size());
  const bool input = function == StatusFunction::read_input_registers;
  const int rc = input ? modbus_read_input_registers(ctx_, address, count, words.data())
                       : modbus_read_registers(ctx_, address, count, words.data());
  if (rc != count) {
    fail(std::string(input ? "read input" : "read holding") + " registers at " + hex16(address) + " on " + peer_,
         rc == -1 ? errno : EMBBADDATA);
  }
}

}  // namespace pushmog::drivers::robotiq
