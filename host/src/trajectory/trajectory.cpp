#include "trajectory/trajectory.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "spec/limits.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::trajectory {

namespace {

void appendVector(std::vector<std::string>& out, const char* prefix, int count) {
  for (int i = 1; i <= count; ++i) out.push_back(prefix + std::to_string(i));
}

// 17 significant digits round-trip any double (and so any float widened to double).
void appendDouble(std::string& line, double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  line += buffer;
}

// Splits one CSV line on commas; the layout has no quoted fields.
std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string::size_type start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

// Counts the columns named prefix1, prefix2, ... starting at index `at`.
int countPrefixed(const std::vector<std::string>& header, std::size_t at, const std::string& prefix) {
  int count = 0;
  while (at + static_cast<std::size_t>(count) < header.size() &&
         header[at + static_cast<std::size_t>(count)] == prefix + std::to_string(count + 1))
    ++count;
  return count;
}

class RowParser {
 public:
  RowParser(const std::string& path, std::size_t line, const std::vector<std::string>& header,
            const std::vector<std::string>& fields)
      : path_(path), line_(line), header_(header), fields_(fields) {}

  std::uint32_t unsignedField() {
    const std::string& text = next();
    if (text.empty() || text[0] == '-' || text[0] == '+' || text[0] == ' ') fail("not an unsigned integer");
    errno = 0;
    char* end = nullptr;
    const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
    if (*end != '\0') fail("not an unsigned integer");
    if (errno == ERANGE || value > std::numeric_limits<std::uint32_t>::max()) fail("out of range for 32 bits");
    return static_cast<std::uint32_t>(value);
  }

  double doubleField() {
    const std::string& text = next();
    if (text.empty() || text[0] == ' ') fail("not a number");
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (*end != '\0') fail("not a number");
    return value;
  }

  std::vector<double> doubles(int count) {
    std::vector<double> out(static_cast<std::size_t>(count));
    for (double& value : out) value = doubleField();
    return out;
  }

 private:
  const std::string& next() {
    current_ = index_++;
    return fields_[current_];
  }
  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(path_,
                     "line " + std::to_string(line_) + " column " + std::to_string(current_ + 1) + " (" +
                         header_[current_] + ")",
                     reason + ": '" + fields_[current_] + "'");
  }

  const std::string& path_;
  std::size_t line_;
  const std::vector<std::string>& header_;
  const std::vector<std::string>& fields_;
  std::size_t index_ = 0;
  std::size_t current_ = 0;
};

}  // namespace

std::vector<std::string> Trajectory::columns() const {
  std::vector<std::string> out{"seq", "step", "t"};
  appendVector(out, "x", n);
  appendVector(out, "xhat", n);
  appendVector(out, "u", m);
  appendVector(out, "y", p);
  out.insert(out.end(), {"cycles", "overruns", "dropped"});
  return out;
}

void writeCsv(const std::string& path, const Trajectory& trajectory) {
  const auto names = trajectory.columns();
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? "," : "") + names[i];
  text += '\n';
  const auto checkSize = [&](const std::vector<double>& values, int expected, const char* what, std::size_t row) {
    if (values.size() != static_cast<std::size_t>(expected))
      throw std::runtime_error(path + ": sample " + std::to_string(row) + " has " + std::to_string(values.size()) +
                               " " + what + " values, expected " + std::to_string(expected));
  };
  for (std::size_t row = 0; row < trajectory.samples.size(); ++row) {
    const Sample& s = trajectory.samples[row];
    checkSize(s.x, trajectory.n, "x", row);
    checkSize(s.xhat, trajectory.n, "xhat", row);
    checkSize(s.u, trajectory.m, "u", row);
    checkSize(s.y, trajectory.p, "y", row);
    std::string line = std::to_string(s.seq) + ',' + std::to_string(s.step) + ',';
    appendDouble(line, s.t);
    for (const auto* values : {&s.x, &s.xhat, &s.u, &s.y})
      for (double v : *values) {
        line += ',';
        appendDouble(line, v);
      }
    line += ',' + std::to_string(s.cycles) + ',' + std::to_string(s.overruns) + ',' + std::to_string(s.dropped) + '\n';
    text += line;
  }
  writeFileAtomically(path, text);
}

Trajectory readCsv(const std::string& path) {
  return parseCsv(readInputFile(path, "file", limits::kMaxCsvBytes), path);
}

Trajectory parseCsv(const std::string& content, const std::string& path) {
  std::istringstream in(content);
  std::string line;
  std::size_t lineNumber = 0;
  const auto nextLine = [&]() -> bool {
    if (!std::getline(in, line)) return false;
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // tolerate CRLF files
    return true;
  };
  if (!nextLine()) throw InputError(path, "line 1", "empty file, expected the header seq,step,t,x1,...");

  // The header fixes n, m and p; it must then be exactly the layout columns() writes.
  const auto header = splitFields(line);
  Trajectory trajectory;
  std::size_t at = 3;
  trajectory.n = countPrefixed(header, at, "x");
  at += static_cast<std::size_t>(trajectory.n) * 2;
  trajectory.m = countPrefixed(header, at, "u");
  at += static_cast<std::size_t>(trajectory.m);
  trajectory.p = countPrefixed(header, at, "y");
  const auto expected = trajectory.columns();
  for (std::size_t i = 0; i < std::max(expected.size(), header.size()); ++i) {
    const std::string column = "line 1 column " + std::to_string(i + 1);
    if (i >= header.size()) throw InputError(path, column, "header ends early, expected '" + expected[i] + "'");
    if (i >= expected.size()) throw InputError(path, column, "unexpected header column '" + header[i] + "'");
    if (header[i] != expected[i])
      throw InputError(path, column, "header column '" + header[i] + "', expected '" + expected[i] + "'");
  }

  while (nextLine()) {
    if (line.empty()) {
      // Only a trailing blank line is allowed: a blank line mid-file is a damaged file.
      std::string rest;
      while (std::getline(in, rest))
        if (!rest.empty() && rest != "\r") throw InputError(path, "line " + std::to_string(lineNumber), "blank line");
      break;
    }
    const auto fields = splitFields(line);
    if (fields.size() != header.size())
      throw InputError(path, "line " + std::to_string(lineNumber),
                       std::to_string(fields.size()) + " fields, expected " + std::to_string(header.size()));
    RowParser parser(path, lineNumber, header, fields);
    Sample s;
    s.seq = parser.unsignedField();
    s.step = parser.unsignedField();
    s.t = parser.doubleField();
    s.x = parser.doubles(trajectory.n);
    s.xhat = parser.doubles(trajectory.n);
    s.u = parser.doubles(trajectory.m);
    s.y = parser.doubles(trajectory.p);
    s.cycles = parser.unsignedField();
    s.overruns = parser.unsignedField();
    s.dropped = parser.unsignedField();
    trajectory.samples.push_back(std::move(s));
  }
  return trajectory;
}

}  // namespace obsctl::trajectory
