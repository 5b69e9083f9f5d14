// SPDX-License-Identifier: Apache-2.0
// Load generator for adom-server over loopback: p50/p99 latency and throughput of Observe and
// KBA SelectObject with 1..16 concurrent clients, each on its own channel. Starts the server
// in-process on a free port (or targets --server HOST:PORT).

#include <grpcpp/grpcpp.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <thread>

#include "adom/generator.h"
#include "adom/io/proto.h"
#include "adom/v1/pile_service.grpc.pb.h"
#include "server.h"

namespace {

using Stub = adom::v1::PileService::Stub;
using Clock = std::chrono::steady_clock;

struct Run {
  std::vector<double> latencies_ms;
  long errors = 0;
  double seconds = 0;
};

grpc::Status one_call(Stub& stub, const std::string& kind, const std::string& session) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  if (kind == "observe") {
    adom::v1::ObserveRequest req;
    req.set_session_id(session);
    adom::v1::ObserveResponse res;
    return stub.Observe(&ctx, req, &res);
  }
  adom::v1::SelectObjectRequest req;
  req.set_session_id(session);
  req.set_selector("kba");
  adom::v1::SelectObjectResponse res;
  return stub.SelectObject(&ctx, req, &res);
}

Run load(const std::string& address, const std::vector<std::string>& sessions,
         const std::string& kind, int clients, double seconds) {
  std::vector<Run> per(clients);
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(seconds));
  {
    std::vector<std::jthread> threads;
    for (int c = 0; c < clients; ++c)
      threads.emplace_back([&, c] {
        grpc::ChannelArguments args;
        args.SetInt("adom.bench.client", c);  // one connection per client
        auto stub = adom::v1::PileService::NewStub(
            grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
        one_call(*stub, kind, sessions[c]);  // connect outside the measurement
        const auto t0 = Clock::now();
        while (Clock::now() < end) {
          const auto a = Clock::now();
          const bool ok = one_call(*stub, kind, sessions[c]).ok();
          per[c].latencies_ms.push_back(
              std::chrono::duration<double, std::milli>(Clock::now() - a).count());
          per[c].errors += !ok;
        }
        per[c].seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      });
  }
  Run all;
  for (const Run& r : per) {
    all.latencies_ms.insert(all.latencies_ms.end(), r.latencies_ms.begin(), r.latencies_ms.end());
    all.errors += r.errors;
    all.seconds = std::max(all.seconds, r.seconds);
  }
  std::sort(all.latencies_ms.begin(), all.latencies_ms.end());
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom-server load benchmark"};
  std::string address, log_level = "info";
  std::vector<int> clients{1, 2, 4, 8, 16};
  double seconds = 3.0;
  int objects = 15;
  app.add_option("--server", address,
                 "HOST:PORT of a running server (default: start one in-process)");
  app.add_option("--clients", clients, "client counts")->delimiter(',')->capture_default_str();
  app.add_option("--seconds", seconds, "seconds per measurement")->capture_default_str();
  app.add_option("--objects", objects, "boxes in each session's pile")->capture_default_str();
  app.add_option("--log-level", log_level,
                 "the in-process server's log level (info logs every call)")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  CLI11_PARSE(app, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt("adom-server"));  // stdout holds the table
  spdlog::set_level(spdlog::level::from_str(log_level));

  std::unique_ptr<adom::server::Server> server;
  if (address.empty()) {
    adom::server::ServerOptions o;
    o.listen = "127.0.0.1:0";
    server = std::move(adom::server::Server::start(o).value());
    address = "127.0.0.1:" + std::to_string(server->port());
  }
  adom::PileSpec spec;
  spec.seed = 2000;
  spec.objects = objects;
  const adom::Scene pile = adom::generate_pile(spec, adom::PhysicsParams{}).value().pile;
  auto stub = adom::v1::PileService::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  const int most = *std::max_element(clients.begin(), clients.end());
  std::vector<std::string> sessions;
  for (int c = 0; c < most; ++c) {
    grpc::ClientContext ctx;
    adom::v1::CreateSessionRequest req;
    *req.mutable_scene() = adom::io::to_proto(pile);
    adom::v1::CreateSessionResponse res;
    if (!stub->CreateSession(&ctx, req, &res).ok())
      return std::fprintf(stderr, "CreateSession failed\n"), 1;
    sessions.push_back(res.session_id());
  }
  std::printf("%zu-box pile, %g s per row, server log level %s\n", pile.boxes.size(), seconds,
              log_level.c_str());
  std::printf("%-8s %8s %10s %10s %12s %8s\n", "call", "clients", "p50 ms", "p99 ms", "calls/s",
              "errors");
  for (const char* kind : {"observe", "kba"})
    for (int c : clients) {
      const Run r = load(address, sessions, kind, c, seconds);
      const auto& l = r.latencies_ms;
      std::printf("%-8s %8d %10.3f %10.3f %12.0f %8ld\n", kind, c, l[l.size() / 2],
                  l[l.size() * 99 / 100], static_cast<double>(l.size()) / r.seconds, r.errors);
      std::fflush(stdout);
    }
}
