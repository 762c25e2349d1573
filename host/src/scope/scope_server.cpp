#include "scope/scope_server.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "link/commands.hpp"
#include "scope/page.hpp"
#include "spec/input_error.hpp"

namespace obsctl::scope {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kRowsPerEvent = 2000;
constexpr auto kCountersEvery = 250ms;
constexpr auto kHeartbeatEvery = 2s;
constexpr std::size_t kMaxCommandLength = 64;

std::string hostWithPort(const std::string& host, int port) {
  const std::string h = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  return h + ":" + std::to_string(port);
}

// One page's stream: where it is in the ring and what it has been told.
struct StreamState {
  std::uint64_t cursor = 0;
  bool layoutSent = false;
  std::uint64_t skipped = 0;
  Clock::time_point lastCounters{};
  Clock::time_point lastWrite = Clock::now();
};

}  // namespace

struct ScopeServer::Impl {
  ScopeFeed& feed;
  ServerOptions options;
  std::string chartJs;
  httplib::Server http;
  std::thread thread;
  int port = 0;
  std::atomic<std::size_t> streams{0};

  Impl(ScopeFeed& f, const ServerOptions& o) : feed(f), options(o), chartJs(readChartJs(o.chartJsPath)) {}

  bool allowed(const httplib::Request& req, httplib::Response& res) const {
    if (!options.bind.token.empty()) {
      const std::string given =
          req.has_param("token") ? req.get_param_value("token") : req.get_header_value("X-Obsctl-Token");
      if (!tokenMatches(given, options.bind.token)) {
        res.status = 403;
        res.set_content("a token is required (?token=...)\n", "text/plain");
        return false;
      }
      return true;
    }
    // Loopback without a token: only requests that name this server (no DNS rebinding).
    const std::string host = req.get_header_value("Host");
    for (const char* name : {"127.0.0.1", "localhost", "::1", options.bind.host.c_str()})
      if (host == hostWithPort(name, port)) return true;
    res.status = 403;
    res.set_content("unexpected Host header\n", "text/plain");
    return false;
  }

  void routes() {
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      return allowed(req, res) ? httplib::Server::HandlerResponse::Unhandled : httplib::Server::HandlerResponse::Handled;
    });
    http.Get("/", [](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_content(livePage(), "text/html; charset=utf-8");
    });
    http.Get("/chart.js", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(chartJs, "application/javascript");
    });
    http.Get("/scope.js", [](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_content(scopeJs(), "application/javascript");
    });
    http.Get("/events", [this](const httplib::Request& req, httplib::Response& res) { events(req, res); });
    http.Post("/command", [this](const httplib::Request& req, httplib::Response& res) { command(req, res); });
  }

  void events(const httplib::Request& req, httplib::Response& res) {
    if (streams.fetch_add(1) >= options.maxStreams) {
      streams.fetch_sub(1);
      res.status = 503;
      res.set_content("too many pages streaming at once\n", "text/plain");
      return;
    }
    auto state = std::make_shared<StreamState>();
    // A reconnecting EventSource says where it was; a new page starts from the oldest kept row.
    if (req.has_header("Last-Event-ID")) {
      try {
        state->cursor = std::stoull(req.get_header_value("Last-Event-ID"));
      } catch (const std::exception&) {
        state->cursor = 0;
      }
    }
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, state](std::size_t, httplib::DataSink& sink) { return streamSome(*state, sink); },
        [this](bool) { streams.fetch_sub(1); });
  }

  // One pass of a page's stream: false ends the connection (the page went away).
  bool streamSome(StreamState& s, httplib::DataSink& sink) {
    const auto write = [&](const std::string& text) {
      s.lastWrite = Clock::now();
      return sink.write(text.data(), text.size());
    };
    if (!s.layoutSent) {
      const std::optional<Layout> layout = feed.layout();
      if (!layout) {
        if (feed.closed()) {
          sink.done();
          return true;
        }
        std::this_thread::sleep_for(100ms);
        return !sink.is_writable || sink.is_writable() ? write(": waiting for the board\n\n") : false;
      }
      s.layoutSent = true;
      if (!write(sseEvent("layout", layoutJson(*layout, options.pwm, true, feed.capacity(), options.commands)))) return false;
    }
    const bool ended = feed.closed();
    const RowBatch b = feed.read(s.cursor, kRowsPerEvent, 100ms);
    s.skipped += b.skipped;
    s.cursor = b.next;
    const std::size_t width = b.rows ? b.values.size() / b.rows : 0;
    if (b.rows > 0 &&
        !write(sseEvent("rows", rowsJson(b.values.data(), b.rows, width, b.skipped), std::to_string(b.next))))
      return false;
    const auto now = Clock::now();
    if (now - s.lastCounters >= kCountersEvery || (ended && b.rows == 0)) {
      s.lastCounters = now;
      const auto [c, seconds] = feed.counters();
      if (!write(sseEvent("counters", countersJson(c, seconds, s.skipped)))) return false;
    }
    if (ended && b.rows == 0) {
      write(sseEvent("end", "{}"));
      sink.done();
      return true;
    }
    if (now - s.lastWrite >= kHeartbeatEvery && !write(": heartbeat\n\n")) return false;
    return true;
  }

  void command(const httplib::Request& req, httplib::Response& res) {
    nlohmann::json out;
    if (!req.has_header("X-Obsctl-Scope")) {
      res.status = 403;
      res.set_content("the page's own requests carry X-Obsctl-Scope\n", "text/plain");
      return;
    }
    const std::string text = req.body;
    out["command"] = text;
    if (!options.commands) {
      res.status = 409;
      out["reply"] = "not sent: this session's firmware takes no commands while it runs";
      out["sent"] = false;
      out["refused"] = false;
      res.set_content(out.dump(), "application/json");
      return;
    }
    try {
      if (text.size() > kMaxCommandLength) throw InputError("page", "command", "longer than 64 characters");
      link::parseCommand(text, "command");  // the CLI's own check: bad input never reaches the board
      const auto wait = std::chrono::duration<double>(options.commandTimeout);
      std::future<CommandReply> reply = feed.request(text);
      if (reply.wait_for(wait) != std::future_status::ready) {
        out["reply"] = "no answer within the timeout (the logger is busy or the board is silent)";
        out["sent"] = false;
        out["refused"] = false;
        res.status = 504;
      } else {
        const CommandReply r = reply.get();
        out["reply"] = r.reply;
        out["sent"] = r.sent;
        out["refused"] = r.refused;
      }
    } catch (const InputError& e) {
      res.status = 400;
      out["reply"] = e.what();
      out["sent"] = false;
      out["refused"] = false;
    }
    res.set_content(out.dump(), "application/json");
  }
};

ScopeServer::ScopeServer(ScopeFeed& feed, const ServerOptions& options) {
  checkBind(options.bind);
  impl_ = std::make_unique<Impl>(feed, options);
  impl_->routes();
  Impl& s = *impl_;
  if (options.bind.port == 0) {
    s.port = s.http.bind_to_any_port(options.bind.host);
  } else {
    s.port = s.http.bind_to_port(options.bind.host, options.bind.port) ? options.bind.port : -1;
  }
  if (s.port <= 0)
    throw std::runtime_error("scope: cannot listen on " + hostWithPort(options.bind.host, options.bind.port) +
                             " (in use, or not an address of this machine)");
  s.thread = std::thread([&s] { s.http.listen_after_bind(); });
}

ScopeServer::~ScopeServer() {
  if (!impl_) return;
  impl_->feed.close();
  // Give each page's stream a moment to send its `end` (a page told the session ended stops
  // reconnecting); a page that does not read is not waited for beyond that.
  const auto deadline = std::chrono::steady_clock::now() + 1s;
  while (impl_->streams.load() > 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  impl_->http.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int ScopeServer::port() const { return impl_->port; }

std::string ScopeServer::url() const {
  const std::string& host = impl_->options.bind.host;
  std::string u = "http://" + hostWithPort(host == "localhost" ? "127.0.0.1" : host, impl_->port) + "/";
  if (!impl_->options.bind.token.empty()) u += "?token=" + impl_->options.bind.token;
  return u;
}

}  // namespace obsctl::scope
