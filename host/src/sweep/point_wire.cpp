#include "sweep/point_wire.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace obsctl::sweep {
namespace {

// Numbers as hexadecimal floats (exact), strings with their length first.
void put(std::ostringstream& s, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a ", v);
  s << buf;
}
void put(std::ostringstream& s, const std::string& v) { s << v.size() << ':' << v; }

double getNumber(std::istringstream& s) {
  std::string token;
  if (!(s >> token)) throw std::runtime_error("sweep point: truncated");
  s.get();  // the separating blank
  return std::strtod(token.c_str(), nullptr);
}
std::string getString(std::istringstream& s) {
  std::size_t n = 0;
  char colon = 0;
  if (!(s >> n) || !s.get(colon) || colon != ':') throw std::runtime_error("sweep point: bad string");
  std::string v(n, '\0');
  if (n > 0 && !s.read(&v[0], static_cast<std::streamsize>(n))) throw std::runtime_error("sweep point: truncated string");
  return v;
}

}  // namespace

std::string encodePoint(const SweepPoint& p) {
  std::ostringstream s;
  put(s, p.value);
  put(s, p.lipschitz);
  put(s, p.limits.observer);
  put(s, p.limits.controller);
  put(s, p.regional ? 1.0 : 0.0);
  put(s, p.seconds);
  put(s, static_cast<double>(p.outcomes.size()));
  for (const MethodOutcome& o : p.outcomes) {
    put(s, o.method);
    put(s, o.step);
    put(s, static_cast<double>(static_cast<int>(o.verdict)));
    put(s, o.margin);
    put(s, o.normK);
    put(s, o.normL);
    put(s, o.status);
    put(s, o.scaled ? 1.0 : 0.0);
    put(s, o.reason);
  }
  return s.str();
}

SweepPoint decodePoint(const std::string& bytes) {
  std::istringstream s(bytes);
  SweepPoint p;
  p.value = getNumber(s);
  p.lipschitz = getNumber(s);
  p.limits.observer = getNumber(s);
  p.limits.controller = getNumber(s);
  p.regional = getNumber(s) != 0.0;
  p.seconds = getNumber(s);
  const auto count = static_cast<std::size_t>(getNumber(s));
  for (std::size_t k = 0; k < count; ++k) {
    MethodOutcome o;
    o.method = getString(s);
    o.step = getString(s);
    o.verdict = static_cast<Verdict>(static_cast<int>(getNumber(s)));
    o.margin = getNumber(s);
    o.normK = getNumber(s);
    o.normL = getNumber(s);
    o.status = getString(s);
    o.scaled = getNumber(s) != 0.0;
    o.reason = getString(s);
    p.outcomes.push_back(std::move(o));
  }
  return p;
}

}  // namespace obsctl::sweep
