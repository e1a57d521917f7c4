#include "pty_transport.hpp"

#include <fcntl.h>
#include <termios.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

namespace pushmog::sim::robotiq {

namespace {

// How often the thread looks at the stop flag, and the longest a half-received frame is waited
// for (a pty delivers a frame at once; a real line at 115200 takes under 2 ms).
constexpr std::uint32_t kPollUs = 50'000;

[[noreturn]] void throw_errno(const char* what) { throw std::system_error(errno, std::generic_category(), what); }

UniqueFd open_master() {
  UniqueFd master(posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC));
  if (!master.valid()) throw_errno("posix_openpt");
  if (grantpt(master.get()) == -1) throw_errno("grantpt");
  if (unlockpt(master.get()) == -1) throw_errno("unlockpt");
  // A client that stops reading must not block the device's writes (and with them stop()).
  const int flags = fcntl(master.get(), F_GETFL);
  if (flags == -1 || fcntl(master.get(), F_SETFL, flags | O_NONBLOCK) == -1) throw_errno("fcntl O_NONBLOCK");
  return master;
}

std::string slave_path(int master) {
  std::array<char, 128> name{};
  if (ptsname_r(master, name.data(), name.size()) != 0) throw_errno("ptsname_r");
  return name.data();
}

// The slave side stays open for the simulator's lifetime: with no slave open the master reads
// EIO at once (a busy loop), and the line settings would fall back to a cooked, echoing tty
// between clients.
UniqueFd open_raw_slave(const std::string& path) {
  UniqueFd slave(open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC));
  if (!slave.valid()) throw_errno("open pty slave");
  termios settings{};
  if (tcgetattr(slave.get(), &settings) == -1) throw_errno("tcgetattr");
  cfmakeraw(&settings);
  if (tcsetattr(slave.get(), TCSANOW, &settings) == -1) throw_errno("tcsetattr");
  return slave;
}

}  // namespace

PtyTransport::PtyTransport(GripperModel& model, std::function<SimTime()> clock, LinkControl& control, int slave_id)
    : control_(control),
      master_(open_master()),
      path_(slave_path(master_.get())),
      responder_(model, std::move(clock), control, slave_id) {
  held_slave_ = open_raw_slave(path_);
  // The device string is never opened: the context works on the master fd handed to it.
  ctx_ = modbus_new_rtu(path_.c_str(), 115200, 'N', 8, 1);
  if (ctx_ == nullptr) throw_errno("modbus_new_rtu");
  if (modbus_set_slave(ctx_, slave_id) == -1 || modbus_set_socket(ctx_, master_.get()) == -1 ||
      modbus_set_indication_timeout(ctx_, 0, kPollUs) == -1 || modbus_set_byte_timeout(ctx_, 0, kPollUs) == -1) {
    const int error = errno;
    modbus_free(ctx_);
    throw std::system_error(error, std::generic_category(), "configure the RTU context");
  }
  thread_.start([this] { run(); });
}

PtyTransport::~PtyTransport() {
  thread_.join();
  // Not modbus_close(): the context never opened anything; the fds close themselves.
  modbus_free(ctx_);
}

void PtyTransport::run() {
  std::array<std::uint8_t, MODBUS_RTU_MAX_ADU_LENGTH> request{};
  while (!control_.stopping()) {
    const int length = modbus_receive(ctx_, request.data());
    if (length > 0) {
      // EAGAIN: nobody reads the line, and a device does not wait for a listener.
      if (responder_.serve(ctx_, request.data(), length) == -1 && errno != EAGAIN) {
        throw std::runtime_error(std::string("RTU reply: ") + modbus_strerror(errno));
      }
      continue;
    }
    // 0: a frame for another slave id.
    if (length == 0 || errno == ETIMEDOUT) continue;
    // A garbled frame, as noise on the line makes: the device ignores it and resynchronises.
    if (errno == EMBBADCRC || errno == EMBBADDATA || errno == EMBMDATA) {
      modbus_flush(ctx_);
      continue;
    }
    throw std::runtime_error(std::string("RTU receive on ") + path_ + ": " + modbus_strerror(errno));
  }
}

}  // namespace pushmog::sim::robotiq
