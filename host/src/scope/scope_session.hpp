// The live scope as a command runs it (obsctl log --scope, obsctl hil --scope): the
// options, their checks, the feed and the server, started before the command opens its port
// so a bad --scope-* is refused before the board is touched.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "scope/page_data.hpp"
#include "scope/scope_feed.hpp"
#include "scope/scope_server.hpp"

namespace obsctl::scope {

struct ScopeOptions {
  bool enabled = false;
  std::string listen = "127.0.0.1:8150";
  bool allowRemote = false;
  std::string token;
  std::size_t history = 65536;  // rows a page that opens or reloads gets first
};

class ScopeSession {
 public:
  // Throws InputError for bad options; std::runtime_error when it cannot listen or read
  // Chart.js. `commands`: whether the page's command buttons reach the firmware.
  ScopeSession(const ScopeOptions& options, const PwmModel& pwm, double commandTimeout, bool commands);
  ScopeFeed& feed() { return *feed_; }
  std::string url() const { return server_->url(); }

 private:
  std::unique_ptr<ScopeFeed> feed_;
  std::unique_ptr<ScopeServer> server_;  // after feed_: stops before the feed goes
};

// nullopt when --scope is not given (and then refuses the other --scope-* options). Says
// "scope: URL" on `announce`. Throws as ScopeSession does.
std::optional<ScopeSession> startScope(const ScopeOptions& options, const PwmModel& pwm, double commandTimeout,
                                       bool commands, std::ostream& announce);

}  // namespace obsctl::scope
