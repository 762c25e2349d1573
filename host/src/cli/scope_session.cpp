#include "cli/scope_session.hpp"

#include <iostream>

#include "spec/input_error.hpp"

namespace obsctl::cli {

ScopeSession::ScopeSession(const ScopeOptions& o, const scope::PwmModel& pwm, double commandTimeout, bool commands) {
  if (o.history < 1 || o.history > (1u << 22))
    throw InputError("command line", "--scope-history", "must be 1 .. 4194304 rows");
  scope::ServerOptions so;
  so.bind = scope::parseListenAddress(o.listen);
  so.bind.allowRemote = o.allowRemote;
  so.bind.token = o.token;
  so.pwm = pwm;
  so.commandTimeout = commandTimeout;
  so.commands = commands;
  feed_ = std::make_unique<scope::ScopeFeed>(o.history);
  server_ = std::make_unique<scope::ScopeServer>(*feed_, so);
}

std::optional<ScopeSession> startScope(const ScopeOptions& o, const scope::PwmModel& pwm, double commandTimeout,
                                       bool commands) {
  if (!o.enabled) {
    if (o.allowRemote || !o.token.empty())
      throw InputError("command line", o.allowRemote ? "--scope-allow-remote" : "--scope-token", "needs --scope");
    return std::nullopt;
  }
  std::optional<ScopeSession> s;
  s.emplace(o, pwm, commandTimeout, commands);
  std::cout << "scope: " << s->url() << std::endl;
  return s;
}

}  // namespace obsctl::cli
