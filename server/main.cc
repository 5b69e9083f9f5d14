// SPDX-License-Identifier: Apache-2.0
// adom-server: serves adom.v1.PileService. Prints "listening on HOST:PORT" on stdout once ready;
// SIGTERM or SIGINT: health NOT_SERVING, running calls get --grace seconds, exit 0.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "adom/version.h"
#include "cli/bad_input.h"
#include "cli/physics_options.h"
#include "server.h"

int main(int argc, char** argv) {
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
  double grace = 10.0, idle = 600.0;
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
  app.add_option("--max-sessions", o.limits.max_sessions, "sessions held at once")
      ->capture_default_str();
  app.add_option("--max-boxes", o.limits.max_boxes, "boxes per pile")->capture_default_str();
  app.add_option("--max-watchers", o.limits.max_watchers, "open WatchSession streams")
      ->capture_default_str();
  app.add_option("--max-frame-bytes", o.limits.rig.frame_bytes,
                 "bytes of a hardware session's current frame (7 a pixel)")
      ->capture_default_str();
  app.add_option("--max-message-bytes", o.max_message_bytes, "largest request or response")
      ->capture_default_str();
  app.add_option("--idle-expiry", idle, "seconds after which an unused session is closed")
      ->capture_default_str();
  app.add_option("--grace", grace, "seconds running calls get to finish on shutdown")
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
  if (!(grace >= 0 && grace <= 3600) || !(idle >= 1 && idle <= 1e7)) {
    std::cerr << "adom-server: --grace must be in [0, 3600] s and --idle-expiry in [1, 1e7] s\n";
    return 2;
  }
  o.limits.idle_expiry = std::chrono::seconds(static_cast<long>(idle));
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
