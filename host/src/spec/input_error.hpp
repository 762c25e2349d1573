// Bad input is reported as one line naming the file, the field and the reason; the
// command line maps it to exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace obsctl {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& reason)
      : std::runtime_error(format(file, field, reason)), file_(file), field_(field), reason_(reason) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, const std::string& field, const std::string& reason) {
    std::string out = file;
    if (!field.empty()) out += ": " + field;
    return oneLine(out + ": " + reason);
  }
  // A file name, key or quoted value may hold a newline or a terminal escape; the message
  // stays one line, with such bytes written as \xNN.
  static std::string oneLine(const std::string& text) {
    static const char* const hex = "0123456789abcdef";
    std::string out;
    for (const char ch : text) {
      const auto c = static_cast<unsigned char>(ch);
      if (c < 0x20 || c == 0x7f) {
        out += "\\x";
        out += hex[c >> 4];
        out += hex[c & 15];
      } else {
        out += ch;
      }
    }
    return out;
  }
  std::string file_;
  std::string field_;
  std::string reason_;
};

}  // namespace obsctl
