// SPDX-License-Identifier: Apache-2.0
// adom-server: serves adom.v1.PileService. Prints "listening on HOST:PORT" on stdout once ready;
// SIGTERM or SIGINT: health NOT_SERVING, running calls get --grace seconds, exit 0.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <functional>
#include <iostream>

#include "adom/limits.h"
#include "adom/version.h"
#include "cli/bad_input.h"
#include "cli/grpc_log.h"
#include "cli/physics_options.h"
#include "server.h"

int main(int argc, char** argv) {
  adom::cli::route_grpc_log_to_debug();
  // Signals are taken by sigwait in this thread only; every thread started later inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  spdlog::set_default_logger(spdlog::stderr_color_mt("adom-server"));
  CLI::App app{"adom-server: piles, selectors and removals over gRPC (adom.v1.PileService)"};
  app.set_version_flag("--version", std::string(adom::version_line()) + " (adom-server)");
  adom::server::ServerOptions o;
  std::string log_level = "info";
  app.add_option("--listen", o.listen, "HOST:PORT to listen on (port 0: a free one, printed)")
      ->capture_default_str();
  app.add_option("--tls-cert", o.tls_cert, "PEM certificate chain (with --tls-key: TLS)");
  app.add_option("--tls-key", o.tls_key, "PEM private key");
  app.add_option("--token-file", o.token_file,
                 "file holding the bearer token every call must carry");
  app.add_option("--plugin-dir", o.plugin_dir, "load selector plug-ins (*.so) from this directory");
  app.add_option("--recordings-dir", o.limits.rig.recordings_dir,
                 "hardware sessions may replay recorded frames from folders in here")
      ->check(CLI::ExistingDirectory);
  // Every number has a declared range, checked before anything starts (exit 2 with the range);
  // its default is the options struct's own.
  double grace = 10;
  struct Number {
    const char* flag;
    const char* what;
    double value, lo, hi;
    bool whole;
    std::function<void(double)> set;
  };
  auto& limits = o.limits;
  std::vector<Number> numbers = {
      {"--max-sessions", "sessions held at once", 1.0 * limits.max_sessions, 1, 4096, true,
       [&](double v) { limits.max_sessions = static_cast<int>(v); }},
      {"--max-boxes", "boxes per pile", 1.0 * limits.max_boxes, 1, adom::kMaxBoxes, true,
       [&](double v) { limits.max_boxes = static_cast<int>(v); }},
      {"--max-watchers", "open WatchSession streams", 1.0 * limits.max_watchers, 1, 100000, true,
       [&](double v) { limits.max_watchers = static_cast<int>(v); }},
      {"--max-frame-bytes", "bytes of a hardware session's current frame (7 a pixel)",
       1.0 * limits.rig.frame_bytes, 1 << 10, 1 << 30, true,
       [&](double v) { limits.rig.frame_bytes = static_cast<long>(v); }},
      {"--max-message-bytes", "largest request or response", 1.0 * o.max_message_bytes, 1 << 10,
       1 << 30, true, [&](double v) { o.max_message_bytes = static_cast<int>(v); }},
      {"--idle-expiry", "seconds after which an unused session is closed",
       1.0 * limits.idle_expiry.count(), 1, 1e7, false,
       [&](double v) { limits.idle_expiry = std::chrono::seconds(static_cast<long>(v)); }},
      {"--max-idle-expiry", "seconds a CreateSession may ask its session to stay unused at most",
       1.0 * limits.max_idle_expiry.count(), 1, 1e7, false,
       [&](double v) { limits.max_idle_expiry = std::chrono::seconds(static_cast<long>(v)); }},
      {"--grace", "seconds running calls get to finish on shutdown", grace, 0, 3600, false,
       [&](double v) { grace = v; }},
      {"--stall-timeout",
       "seconds a stream's message may wait for its client to read before the call is cancelled",
       std::chrono::duration<double>(limits.stall).count(), 0.1, 3600, false,
       [&](double v) { limits.stall = std::chrono::milliseconds(std::lround(v * 1000)); }},
  };
  for (Number& n : numbers)
    app.add_option(n.flag, n.value,
                   std::string(n.what) + " [" + fmt::format("{:g}", n.lo) + ", " +
                       fmt::format("{:g}", n.hi) + "]")
        ->capture_default_str();
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  adom::cli::PhysicsOptions
      physics;  // sessions' default; CreateSessionRequest.physics overrides it
  adom::cli::add_physics_options(&app, physics);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  for (const Number& n : numbers)
    if (!(n.value >= n.lo && n.value <= n.hi) || (n.whole && n.value != std::floor(n.value))) {
      std::cerr << fmt::format("adom-server: {} must be {} in [{:g}, {:g}], not {:g}\n", n.flag,
                               n.whole ? "a whole number" : "a number", n.lo, n.hi, n.value);
      return 2;
    }
  for (const Number& n : numbers) n.set(n.value);
  try {
    o.physics = adom::cli::physics_from(physics);
  } catch (const adom::cli::BadInput& e) {
    std::cerr << "adom-server: " << e.message << "\n";
    return 2;
  }

  auto server = adom::server::Server::start(o);
  if (!server) {
    std::cerr << "adom-server: " << server.error() << "\n";
    return 2;
  }
  const std::string host = o.listen.substr(0, o.listen.rfind(':'));
  std::cout << "listening on " << host << ":" << (*server)->port() << std::endl;
  spdlog::info("listening on {}:{}{}{}", host, (*server)->port(),
               o.tls_cert.empty() ? "" : " (TLS)", o.token_file.empty() ? "" : " (token required)");

  int sig = 0;
  sigwait(&signals, &sig);
  spdlog::info("signal {}: shutting down, {:.1f} s grace", sig, grace);
  (*server)->shutdown(std::chrono::milliseconds(static_cast<long>(grace * 1000)));
  return 0;
}
