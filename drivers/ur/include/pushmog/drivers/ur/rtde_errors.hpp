// Why an RTDE exchange failed. Every kind derives from RtdeError, so a caller that only needs
// "RTDE failed" catches one type; the concrete type says what to do next: reconnect after
// RtdeConnectFailed / RtdeConnectionLost, fix the recipe after RtdeFieldNotFound, free the
// registers (or use 24..47) after RtdeFieldInUse. Caller mistakes (a value of the wrong type,
// a field not in the recipe) are std::invalid_argument, as everywhere in the project.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace pushmog::drivers::ur {

class RtdeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The TCP connection could not be opened: refused, unreachable, or not within the timeout.
class RtdeConnectFailed : public RtdeError {
 public:
  using RtdeError::RtdeError;
};

// An open session ended: the controller closed it, the network failed, or the client closed it
// (disconnect(), or after a reply that never came, since later replies would be misread).
class RtdeConnectionLost : public RtdeError {
 public:
  using RtdeError::RtdeError;
};

// No reply, or no new state, within the time the caller allowed.
class RtdeTimeout : public RtdeError {
 public:
  using RtdeError::RtdeError;
};

// The peer broke the protocol: a reply of the wrong kind, a data package for a recipe it never
// announced, a setup reply whose type count differs from the names sent.
class RtdeProtocolError : public RtdeError {
 public:
  using RtdeError::RtdeError;
};

// Bytes that are not a valid package: a size field below 3 or beyond the bytes given, an
// unknown package type, a payload of the wrong length, an unknown type name.
class RtdeMalformedPackage : public RtdeProtocolError {
 public:
  using RtdeProtocolError::RtdeProtocolError;
};

// The controller refused protocol versions 2 and 1.
class RtdeIncompatibleVersion : public RtdeError {
 public:
  using RtdeError::RtdeError;
};

// The controller did not accept START or PAUSE, or gave a setup recipe id 0 while naming no
// refused field.
class RtdeRequestRefused : public RtdeError {
 public:
  using RtdeError::RtdeError;
};

// A setup the controller refused field by field; fields() lists the refused names in request
// order.
class RtdeFieldsRefused : public RtdeError {
 public:
  RtdeFieldsRefused(const std::string& what, std::vector<std::string> fields);
  const std::vector<std::string>& fields() const { return fields_; }

 private:
  std::vector<std::string> fields_;
};

// The controller does not know these names (a typo, or a field newer than its software).
class RtdeFieldNotFound : public RtdeFieldsRefused {
 public:
  explicit RtdeFieldNotFound(std::vector<std::string> fields);
};

// Another RTDE client or an enabled fieldbus adapter (EtherNet/IP, PROFINET, Modbus) controls
// these inputs; only one client may write a field at a time.
class RtdeFieldInUse : public RtdeFieldsRefused {
 public:
  explicit RtdeFieldInUse(std::vector<std::string> fields);
};

}  // namespace pushmog::drivers::ur
