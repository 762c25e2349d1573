// The live scope's HTTP server (cpp-httplib, on its own threads):
//   GET  /           the page
//   GET  /chart.js   Debian's Chart.js;  GET /scope.js  the page's code
//   GET  /events     Server-Sent Events: the layout, the kept rows, then rows as they come
//                    and the counters four times a second; resumes after Last-Event-ID
//   POST /command    a command as `--send` takes it; answers with the firmware's reply
// It reads the feed and never writes to the logger: a page's slowness stays in its own
// connection. Requests must name this server in Host (a page elsewhere that resolves its
// name to 127.0.0.1 gets nothing), POSTs must carry X-Obsctl-Scope (which a page on
// another origin cannot send without a preflight this server never answers), and with a
// token every request must carry it (?token= or X-Obsctl-Token).
#pragma once

#include <memory>
#include <string>

#include "scope/bind_policy.hpp"
#include "scope/page_data.hpp"
#include "scope/scope_feed.hpp"

namespace obsctl::scope {

struct ServerOptions {
  BindRequest bind;
  PwmModel pwm;
  std::string chartJsPath = "/usr/share/javascript/chart.js/chart.min.js";
  std::size_t maxStreams = 4;     // pages streaming at once; more get 503
  double commandTimeout = 5.0;    // seconds a POST waits for the logger to send and hear back
  bool commands = true;           // false: the firmware takes none now (obsctl hil); POSTs get 409
};

class ScopeServer {
 public:
  // Checks the bind (InputError), reads Chart.js (std::runtime_error), binds and starts
  // serving (std::runtime_error when the address cannot be bound).
  ScopeServer(ScopeFeed& feed, const ServerOptions& options);
  ~ScopeServer();  // stops serving and joins its threads
  ScopeServer(const ScopeServer&) = delete;
  ScopeServer& operator=(const ScopeServer&) = delete;

  int port() const;
  // http://127.0.0.1:PORT/ (with ?token=... when there is one).
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace obsctl::scope
