#pragma once
// The error of an arm file that cannot be read or written (io/arm_file.hpp): the file, the line and
// the field (a JSON pointer) of what is wrong.

#include <stdexcept>
#include <string>
#include <utility>

namespace modalkin::io {

// what(): "file:line: /json/pointer: message" (line 0, not known: "file: /json/pointer: message").
class ArmFileError : public std::runtime_error {
 public:
  ArmFileError(std::string source, int line, std::string field, const std::string& message)
      : std::runtime_error(compose(source, line, field, message)),
        source_(std::move(source)),
        field_(std::move(field)),
        line_(line) {}
  const std::string& source() const noexcept { return source_; }
  int line() const noexcept { return line_; }                   // 1-based; 0 when not known
  const std::string& field() const noexcept { return field_; }  // a JSON pointer, "" for the whole file

 private:
  static std::string compose(const std::string& source, int line, const std::string& field,
                             const std::string& message) {
    std::string out = source;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
    if (!field.empty()) out += field + ": ";
    return out + message;
  }
  std::string source_, field_;
  int line_;
};

}  // namespace modalkin::io
