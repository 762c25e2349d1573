#include "scope/scope_session.hpp"

#include "spec/input_error.hpp"

namespace obsctl::scope {

ScopeSession::ScopeSession(const ScopeOptions& o, const PwmModel& pwm, double commandTimeout, bool commands) {
  if (o.history < 1 || o.history > (1u << 22))
    throw InputError("command line", "--scope-history", "must be 1 .. 4194304 rows");
  ServerOptions so;
  so.bind = parseListenAddress(o.listen);
  so.bind.allowRemote = o.allowRemote;
  so.bind.token = o.token;
  so.pwm = pwm;
  so.commandTimeout = commandTimeout;
  so.commands = commands;
  feed_ = std::make_unique<ScopeFeed>(o.history);
  server_ = std::make_unique<ScopeServer>(*feed_, so);
}

std::optional<ScopeSession> startScope(const ScopeOptions& o, const PwmModel& pwm, double commandTimeout,
                                       bool commands, std::ostream& announce) {
  if (!o.enabled) {
    if (o.allowRemote || !o.token.empty())
      throw InputError("command line", o.allowRemote ? "--scope-allow-remote" : "--scope-token", "needs --scope");
    return std::nullopt;
  }
  std::optional<ScopeSession> s;
  s.emplace(o, pwm, commandTimeout, commands);
  announce << "scope: " << s->url() << std::endl;
  return s;
}

}  // namespace obsctl::scope
