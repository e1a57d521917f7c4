#include "pushmog/sim/robotiq/gripper_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushmog::sim::robotiq {

using drivers::robotiq::ActivationStatus;
using drivers::robotiq::FaultClass;
using drivers::robotiq::ObjectStatus;
using drivers::robotiq::RegisterWords;

namespace {

double seconds_between(SimTime from, SimTime to) {
  return std::max(0.0, std::chrono::duration<double>(to - from).count());
}

const GripperModelOptions& checked(const GripperModelOptions& o) {
  if (!(o.min_speed_m_s > 0.0) || !(o.max_speed_m_s >= o.min_speed_m_s) || !(o.release_speed_m_s > 0.0)) {
    throw std::invalid_argument("GripperModelOptions: need 0 < min_speed_m_s <= max_speed_m_s, release_speed_m_s > 0");
  }
  if (o.max_contact_current < o.moving_current) {
    throw std::invalid_argument("GripperModelOptions: max_contact_current must not be below moving_current");
  }
  if (o.activation_time < std::chrono::milliseconds::zero() || o.squeeze_time < std::chrono::milliseconds::zero() ||
      o.status_period < std::chrono::milliseconds::zero()) {
    throw std::invalid_argument("GripperModelOptions: durations must not be negative");
  }
  return o;
}

}  // namespace

GripperModel::GripperModel(GripperModelOptions options, std::shared_ptr<GripperBackend> backend)
    : options_(checked(options)),
      backend_(backend ? std::move(backend) : std::make_shared<EmptyBackend>()),
      position_(options_.initial_position.value_or(options_.fingers.open_position())) {}

void GripperModel::set_backend(std::shared_ptr<GripperBackend> backend) {
  std::lock_guard lock(mutex_);
  backend_ = backend ? std::move(backend) : std::make_shared<EmptyBackend>();
}

double GripperModel::speed_m_s(std::uint8_t speed) const {
  return options_.min_speed_m_s + (options_.max_speed_m_s - options_.min_speed_m_s) * speed / 255.0;
}

bool GripperModel::released() const {
  return latched_fault_ == FaultCode::automatic_release_in_progress ||
         latched_fault_ == FaultCode::automatic_release_completed;
}

bool GripperModel::halted() const {
  return injected_fault_ != FaultCode::none || over_temperature_ ||
         (latched_fault_ != FaultCode::none && latched_fault_ != FaultCode::automatic_release_in_progress);
}

FaultCode GripperModel::shown_fault() const {
  if (injected_fault_ != FaultCode::none) return injected_fault_;
  if (latched_fault_ != FaultCode::none) return latched_fault_;
  if (over_temperature_) return FaultCode::over_temperature;
  return priority_fault_;
}

void GripperModel::halt() {
  // advance() has already brought the fingers to where they are now; they stay there.
  motion_.reset();
  delayed_go_ = false;
  if (activation_ == ActivationStatus::activating) activation_done_.reset();
}

void GripperModel::reset_device() {
  activation_ = ActivationStatus::reset;
  activation_done_.reset();
  delayed_go_ = false;
  object_ = ObjectStatus::moving;
  motion_.reset();
  contact_at_.reset();
  // A major fault whose cause persists latches again at once.
  latched_fault_ = drivers::robotiq::fault_class(injected_fault_) == FaultClass::major ? injected_fault_
                                                                                       : FaultCode::none;
  priority_fault_ = FaultCode::none;
}

void GripperModel::advance(SimTime now) {
  if (activation_ == ActivationStatus::activating && activation_done_ && now >= *activation_done_) {
    const SimTime done = *activation_done_;
    activation_ = ActivationStatus::active;
    activation_done_.reset();
    if (delayed_go_) {
      delayed_go_ = false;
      priority_fault_ = FaultCode::none;
      start_motion(done);
    }
  }
  if (!motion_) {
    if (object_ == ObjectStatus::contact_while_closing && !backend_->still_holding(options_.fingers.opening_at(position_))) {
      start_motion(now);
    }
    return;
  }
  const double distance = std::abs(motion_->stop - motion_->from);
  const double travelled = motion_->steps_per_s * seconds_between(motion_->start, now);
  if (travelled < distance) {
    position_ = motion_->from + std::copysign(travelled, motion_->stop - motion_->from);
    return;
  }
  position_ = motion_->stop;
  const SimTime arrival =
      motion_->start + std::chrono::duration_cast<SimTime::duration>(
                           std::chrono::duration<double>(distance / motion_->steps_per_s));
  if (motion_->release) {
    latched_fault_ = FaultCode::automatic_release_completed;
  } else {
    object_ = motion_->end;
    if (object_ != ObjectStatus::at_position) contact_at_ = arrival;
  }
  motion_.reset();
}

void GripperModel::start_motion(SimTime now) {
  const auto& fingers = options_.fingers;
  const double target = std::clamp<double>(command_.position, fingers.open_position(), fingers.closed_position());
  const double speed = speed_m_s(command_.speed);
  object_ = ObjectStatus::moving;
  contact_at_.reset();
  Motion motion{position_, target, now, speed / fingers.metres_per_step(), ObjectStatus::at_position, false};
  if (target != position_) {
    const FingerStroke stroke{fingers.opening_at(position_), fingers.opening_at(target), speed,
                              command_.force / 255.0};
    if (const auto contact = backend_->contact_opening(stroke)) {
      const double low = std::min(stroke.from_opening_m, stroke.to_opening_m);
      const double high = std::max(stroke.from_opening_m, stroke.to_opening_m);
      motion.stop = fingers.exact_position_for(std::clamp(*contact, low, high));
      motion.end = stroke.closing() ? ObjectStatus::contact_while_closing : ObjectStatus::contact_while_opening;
    }
  }
  motion_ = motion;
}

void GripperModel::start_release(SimTime now) {
  const auto& fingers = options_.fingers;
  const double target = command_.release_direction == drivers::robotiq::ReleaseDirection::opening
                            ? fingers.open_position()
                            : fingers.closed_position();
  activation_ = ActivationStatus::reset;
  activation_done_.reset();
  delayed_go_ = false;
  contact_at_.reset();
  latched_fault_ = FaultCode::automatic_release_in_progress;
  // Objects do not stop a release: it drives to the end of travel.
  motion_ = Motion{position_, target, now, options_.release_speed_m_s / fingers.metres_per_step(),
                   ObjectStatus::at_position, true};
}

void GripperModel::write_commands(std::size_t first, std::span<const std::uint16_t> words, SimTime now) {
  if (first + words.size() > kBlockRegisters) {
    throw std::out_of_range("GripperModel::write_commands: registers past the command block");
  }
  std::lock_guard lock(mutex_);
  advance(now);
  std::copy(words.begin(), words.end(), command_words_.begin() + static_cast<std::ptrdiff_t>(first));
  const GripperCommand previous = command_;
  command_ = drivers::robotiq::decode_command(RegisterWords{command_words_[0], command_words_[1], command_words_[2]});

  if (!command_.activate) {
    reset_device();
    if (command_.go_to) priority_fault_ = FaultCode::activation_bit_not_set;
    return;
  }
  if (!previous.activate) {
    activation_ = ActivationStatus::activating;
    activation_done_ = now + options_.activation_time;
    if (halted()) halt();
  }
  // An automatic release overrides every command but rACT, and needs a reset once begun.
  if (released()) return;
  if (command_.automatic_release) {
    start_release(now);
    return;
  }
  if (!command_.go_to) {
    motion_.reset();
      delayed_go_ = false;
    return;
  }
  if (activation_ == ActivationStatus::activating) {
    priority_fault_ = FaultCode::action_delayed;
    delayed_go_ = !halted();
    return;
  }
  if (activation_ != ActivationStatus::active || halted()) return;
  priority_fault_ = FaultCode::none;
  start_motion(now);
}

GripperStatus GripperModel::current_status(SimTime now) const {
  GripperStatus s;
  s.state.activated = command_.activate;
  // gGTO echoes rGTO, except that an automatic release overrides it.
  s.state.going = command_.go_to && !released();
  s.state.activation = activation_;
  s.state.object = object_;
  s.fault = shown_fault();
  s.position_echo = command_.position;
  s.position = static_cast<std::uint8_t>(std::clamp(std::lround(position_), 0L, 255L));
  if (motion_) {
    s.current = options_.moving_current;
  } else if (contact_at_ && now - *contact_at_ < options_.squeeze_time) {
    const double span = options_.max_contact_current - options_.moving_current;
    s.current = static_cast<std::uint8_t>(std::lround(options_.moving_current + span * command_.force / 255.0));
  }
  return s;
}

StatusBlock GripperModel::read_status(SimTime now) {
  std::lock_guard lock(mutex_);
  if (!published_at_ || now - *published_at_ >= options_.status_period) {
    advance(now);
    const RegisterWords words = drivers::robotiq::encode_status(current_status(now));
    published_ = StatusBlock{words[0], words[1], words[2]};
    published_at_ = now;
  }
  return published_;
}

GripperStatus GripperModel::status(SimTime now) {
  std::lock_guard lock(mutex_);
  advance(now);
  return current_status(now);
}

double GripperModel::opening_m(SimTime now) {
  std::lock_guard lock(mutex_);
  advance(now);
  return options_.fingers.opening_at(position_);
}

void GripperModel::inject_fault(FaultCode code, SimTime now) {
  if (code == FaultCode::none) throw std::invalid_argument("GripperModel::inject_fault: use clear_fault()");
  std::lock_guard lock(mutex_);
  advance(now);
  injected_fault_ = code;
  if (drivers::robotiq::fault_class(code) == FaultClass::major) latched_fault_ = code;
  halt();
}

void GripperModel::clear_fault(SimTime now) {
  std::lock_guard lock(mutex_);
  advance(now);
  injected_fault_ = FaultCode::none;
}

void GripperModel::set_temperature(double celsius, SimTime now) {
  std::lock_guard lock(mutex_);
  advance(now);
  if (celsius >= 85.0) {
    if (!over_temperature_) {
      over_temperature_ = true;
      halt();
    }
  } else if (celsius < 80.0) {
    over_temperature_ = false;
  }
}

}  // namespace pushmog::sim::robotiq
