// SPDX-License-Identifier: Apache-2.0
// Clear a pile over adom's gRPC API with the generated C++ stubs alone: create a session, then
// observe, select and remove until no box is left (or the selector finds no safe option), then
// close the session. The same steps as examples/python/clear_pile.py, and the same output.
//
//   build/examples/adom-example-clear-pile --server 127.0.0.1:50051

#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "adom/v1/pile_service.grpc.pb.h"

namespace {

namespace v1 = adom::v1;

struct Options {
  std::string server = "127.0.0.1:50051", token_file, engine, selector = "kba", knowledge = "full";
  uint64_t seed = 7;
  int objects = 8;
  double timeout = 120.0;
};

struct CallFailed {
  std::string method;
  grpc::Status status;
};

// One adom session: every call carries the deadline and the token.
class Session {
 public:
  Session(std::shared_ptr<grpc::Channel> channel, const Options& o, std::string token)
      : stub_(v1::PileService::NewStub(channel)), options_(o), token_(std::move(token)) {
    v1::CreateSessionRequest req;
    req.mutable_generator()->set_seed(o.seed);
    req.mutable_generator()->set_objects(o.objects);
    req.mutable_physics()->set_engine(o.engine);
    id_ = call("CreateSession", &v1::PileService::Stub::CreateSession, req).session_id();
  }
  const std::string& id() const { return id_; }
  void close() {
    v1::CloseSessionRequest req;
    req.set_session_id(id_);
    call("CloseSession", &v1::PileService::Stub::CloseSession, req);
  }

  template <class Request, class Response>
  Response call(const char* method,
                grpc::Status (v1::PileService::Stub::*rpc)(grpc::ClientContext*, const Request&,
                                                           Response*),
                const Request& req) {
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::milliseconds(static_cast<long>(options_.timeout * 1e3)));
    if (!token_.empty()) ctx.AddMetadata("authorization", "Bearer " + token_);
    Response res;
    const grpc::Status s = ((*stub_).*rpc)(&ctx, req, &res);
    if (!s.ok()) throw CallFailed{method, s};
    return res;
  }

 private:
  std::unique_ptr<v1::PileService::Stub> stub_;
  Options options_;
  std::string token_, id_;
};

const char* code_name(grpc::StatusCode code) {
  static const char* const names[] = {"OK",
                                      "CANCELLED",
                                      "UNKNOWN",
                                      "INVALID_ARGUMENT",
                                      "DEADLINE_EXCEEDED",
                                      "NOT_FOUND",
                                      "ALREADY_EXISTS",
                                      "PERMISSION_DENIED",
                                      "RESOURCE_EXHAUSTED",
                                      "FAILED_PRECONDITION",
                                      "ABORTED",
                                      "OUT_OF_RANGE",
                                      "UNIMPLEMENTED",
                                      "INTERNAL",
                                      "UNAVAILABLE",
                                      "DATA_LOSS",
                                      "UNAUTHENTICATED"};
  const int i = static_cast<int>(code);
  return i >= 0 && i < 17 ? names[i] : "UNKNOWN";
}

v1::KnowledgeMode knowledge_mode(const std::string& name) {
  if (name == "partial") return v1::KNOWLEDGE_MODE_PARTIAL;
  if (name == "perceived") return v1::KNOWLEDGE_MODE_PERCEIVED;
  return v1::KNOWLEDGE_MODE_FULL;
}

void clear(Session& s, const Options& o) {
  v1::Knowledge knowledge;
  knowledge.set_mode(knowledge_mode(o.knowledge));
  double total = 0.0;
  for (int step = 0;;) {
    v1::ObserveRequest look;
    look.set_session_id(s.id());
    *look.mutable_knowledge() = knowledge;
    if (s.call("Observe", &v1::PileService::Stub::Observe, look).objects_size() == 0) {
      std::printf("cleared in %d removals, total sum dU %.4g J\n", step, total);
      return;
    }
    v1::SelectObjectRequest pick;
    pick.set_session_id(s.id());
    pick.set_selector(o.selector);
    *pick.mutable_knowledge() = knowledge;
    const v1::SelectResult result =
        s.call("SelectObject", &v1::PileService::Stub::SelectObject, pick).result();
    if (!result.has_selected()) {
      std::printf("%s found no safe option among %d boxes; stopping\n", o.selector.c_str(),
                  result.observed_size());
      return;
    }
    ++step;
    v1::RemoveObjectRequest removal;
    removal.set_session_id(s.id());
    removal.set_object_id(result.selected());
    if (result.has_direction()) *removal.mutable_approach() = result.direction();  // KBA's lift
    const v1::RemoveObjectResponse answer =
        s.call("RemoveObject", &v1::PileService::Stub::RemoveObject, removal);
    total += answer.result().sum_du();
    std::printf("step %d: removed box %d: max dU %.4g J, sum dU %.4g J, %d left\n", step,
                result.selected(), answer.result().max_du(), answer.result().sum_du(),
                answer.scene().objects_size());
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Clear a pile over adom's gRPC API (the C++ twin of examples/python/clear_pile.py)"};
  app.add_option("--server", o.server, "HOST:PORT of adom-server")->capture_default_str();
  app.add_option("--token-file", o.token_file, "send this file's token as 'authorization: Bearer'");
  app.add_option("--seed", o.seed, "seed of the generated pile")
      ->capture_default_str()
      ->check([](const std::string& v) {  // CLI11 would wrap -1 to 2^64 - 1
        return v.find('-') == std::string::npos ? std::string() : std::string("must be >= 0");
      });
  app.add_option("--objects", o.objects, "boxes in the pile (0: 5..25)")->capture_default_str();
  app.add_option("--engine", o.engine, "physics engine (the server's when empty)");
  app.add_option("--selector", o.selector, "a selector the server lists")->capture_default_str();
  app.add_option("--knowledge", o.knowledge)
      ->check(CLI::IsMember({"full", "partial", "perceived"}))
      ->capture_default_str();
  app.add_option("--timeout", o.timeout, "seconds per call")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // help, or the error as a sentence
  }

  std::string token;
  if (!o.token_file.empty()) {
    std::ifstream in(o.token_file);
    if (!in) {
      std::fprintf(stderr, "clear_pile: cannot read %s\n", o.token_file.c_str());
      return 2;
    }
    std::stringstream text;
    text << in.rdbuf();
    token = text.str();
    while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back())))
      token.pop_back();
  }
  const auto channel = grpc::CreateChannel(o.server, grpc::InsecureChannelCredentials());
  std::unique_ptr<Session> session;
  try {
    session = std::make_unique<Session>(channel, o, token);
    std::printf("session %s: clearing with %s (%s knowledge)\n", session->id().c_str(),
                o.selector.c_str(), o.knowledge.c_str());
    clear(*session, o);
    session->close();
    return 0;
  } catch (const CallFailed& f) {
    std::fprintf(stderr, "clear_pile: %s failed: %s: %s\n", f.method.c_str(),
                 code_name(f.status.error_code()), f.status.error_message().c_str());
    if (session && f.method != "CloseSession") {
      try {
        session->close();
      } catch (const CallFailed&) {  // the first failure is the one to report
      }
    }
    return 1;
  }
}
