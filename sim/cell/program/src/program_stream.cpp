#include <cctype>
#include <string>
#include <utility>

#include "pushmog/drivers/ur/script_client.hpp"
#include "pushmog/sim/program/script_port_server.hpp"

namespace pushmog::sim::program {

namespace {

bool starts_program(std::string_view line) { return line.starts_with("def ") || line.starts_with("sec "); }

std::string framing_error(const std::string& text) {
  try {
    drivers::ur::check_program_framing(text);
  } catch (const drivers::ur::ScriptError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

std::string program_name(std::string_view program) {
  if (!starts_program(program)) return {};
  std::string_view rest = program.substr(4);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  std::size_t end = 0;
  while (end < rest.size() && (std::isalnum(static_cast<unsigned char>(rest[end])) != 0 || rest[end] == '_')) ++end;
  return std::string(rest.substr(0, end));
}

ProgramStream::ProgramStream(std::size_t max_program_bytes) : max_program_bytes_(max_program_bytes) {}

std::vector<ProgramStream::Item> ProgramStream::feed(std::string_view bytes) {
  std::vector<Item> out;
  std::size_t from = 0;
  while (from < bytes.size()) {
    const std::size_t newline = bytes.find('\n', from);
    if (newline == std::string_view::npos) {
      partial_line_.append(bytes.substr(from));
      if (partial_line_.size() > max_program_bytes_) {
        out.push_back({Item::Kind::ignored, partial_line_.substr(0, 80),
                       "a line longer than " + std::to_string(max_program_bytes_) + " bytes"});
        partial_line_.clear();
        program_.clear();
        in_program_ = false;
        overflowed_ = true;  // the rest of this line, and of its program, goes too
      }
      break;
    }
    partial_line_.append(bytes.substr(from, newline - from));
    from = newline + 1;
    take_line(std::exchange(partial_line_, std::string()), out);
  }
  return out;
}

void ProgramStream::take_line(std::string line, std::vector<Item>& out) {
  if (overflowed_) {
    // Skipping the rest of a program that was too long: up to its final `end`, or a line that
    // cannot belong to it.
    if (line == "end" || (!line.empty() && line.front() != ' ')) overflowed_ = false;
    return;
  }
  if (!in_program_) {
    if (line.empty()) return;
    if (starts_program(line)) {
      in_program_ = true;
      program_ = line + "\n";
      return;
    }
    const std::string text = line + "\n";
    out.push_back({Item::Kind::ignored, line, framing_error(text)});
    return;
  }
  program_ += line;
  program_ += '\n';
  if (program_.size() > max_program_bytes_) {
    out.push_back({Item::Kind::ignored, program_.substr(0, program_.find('\n')),
                   "a program longer than " + std::to_string(max_program_bytes_) + " bytes"});
    program_.clear();
    in_program_ = false;
    overflowed_ = line != "end";
    return;
  }
  if (line != "end") return;
  in_program_ = false;
  std::string program = std::exchange(program_, std::string());
  std::string error = framing_error(program);
  if (error.empty()) {
    out.push_back({Item::Kind::program, std::move(program), {}});
  } else {
    out.push_back({Item::Kind::ignored, std::move(program), std::move(error)});
  }
}

std::vector<ProgramStream::Item> ProgramStream::finish() {
  std::vector<Item> out;
  if (in_program_ || !partial_line_.empty()) {
    std::string text = program_ + partial_line_;
    std::string reason = in_program_ ? "the connection closed before the program's final 'end' line"
                                     : "the connection closed in the middle of a line (no final newline)";
    out.push_back({Item::Kind::ignored, std::move(text), std::move(reason)});
  }
  program_.clear();
  partial_line_.clear();
  in_program_ = false;
  overflowed_ = false;
  return out;
}

}  // namespace pushmog::sim::program
