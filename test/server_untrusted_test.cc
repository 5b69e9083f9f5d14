// SPDX-License-Identifier: Apache-2.0
// Untrusted requests against the adom-server binary: every string field of every request message
// (found by reflection over the descriptors, map keys and values included) with a forged log
// line, a 1 MiB value and invalid UTF-8; request bytes that are not a message at all; and
// thousands of watch streams, which must not cost a thread each.

#include <google/protobuf/descriptor.h>
#include <google/protobuf/dynamic_message.h>
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "adom/limits.h"
#include "test_utilities/scenes.h"
#include "test_utilities/server_process.h"
#include "test_utilities/test_server.h"
#include "test_utilities/watch_reactor.h"

namespace adom {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using grpc::StatusCode;
using testing::rpc;
using Stub = v1::PileService::Stub;

const std::string kForged = "s1\n[forged] rpc=Fake session=- status=0";
const std::string kHuge(1 << 20, 'x');
const std::string kNotUtf8 = "\xff\xfe\xc0\x80";

// One request's bytes to `method`, as a generic call (the same wire for unary and streaming
// methods): the status and, for a stream, the events read before it.
grpc::Status call_raw(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                      const std::string& bytes) {
  grpc::GenericStub generic(channel);
  grpc::CompletionQueue cq;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  void* tag = nullptr;
  bool ok = false;
  auto call = generic.PrepareCall(&ctx, method, &cq);
  call->StartCall(reinterpret_cast<void*>(1));
  cq.Next(&tag, &ok);
  grpc::Slice slice(bytes.data(), bytes.size());
  grpc::ByteBuffer request(&slice, 1);
  call->WriteLast(request, grpc::WriteOptions(), reinterpret_cast<void*>(2));
  cq.Next(&tag, &ok);
  grpc::ByteBuffer reply;
  for (int events = 0; events < 4; ++events) {  // a watch stream: its first events, then cancel
    call->Read(&reply, reinterpret_cast<void*>(3));
    if (!cq.Next(&tag, &ok) || !ok) break;
    if (events == 3) ctx.TryCancel();
  }
  if (ok) ctx.TryCancel();
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(4));
  cq.Next(&tag, &ok);
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  return status;
}

// Paths to every string field below `type` (fields of fields, map entries' keys and values),
// each as the chain of fields that leads to it. Recursion stops at a depth that covers the schema.
using Path = std::vector<const FieldDescriptor*>;
void string_paths(const Descriptor* type, Path prefix, std::vector<Path>& out, int depth = 0) {
  if (depth > 5) return;
  for (int i = 0; i < type->field_count(); ++i) {
    const FieldDescriptor* f = type->field(i);
    Path path = prefix;
    path.push_back(f);
    if (f->type() == FieldDescriptor::TYPE_STRING)
      out.push_back(path);
    else if (f->type() == FieldDescriptor::TYPE_MESSAGE)
      string_paths(f->message_type(), path, out, depth + 1);
  }
}

// Sets the string at the end of `path` to `value` (a repeated field or map gets one element).
void set_path(Message& m, const Path& path, size_t i, const std::string& value) {
  const FieldDescriptor* f = path[i];
  const auto* r = m.GetReflection();
  if (i + 1 == path.size()) {
    if (f->is_repeated())
      r->AddString(&m, f, value);
    else
      r->SetString(&m, f, value);
    return;
  }
  Message* child = f->is_repeated() ? r->AddMessage(&m, f) : r->MutableMessage(&m, f);
  set_path(*child, path, i + 1, value);
}

std::string name_of(const Path& path) {
  std::string n;
  for (const FieldDescriptor* f : path) n += (n.empty() ? "" : ".") + f->name();
  return n;
}

bool printable(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

TEST(Untrusted, EveryStringFieldOfEveryRequestIsContainedInStatusAndLog) {
  const std::string log =
      (std::filesystem::temp_directory_path() / ("adom_untrusted_" + std::to_string(getpid())))
          .string();
  testing::Child child = testing::spawn_server({"--log-level", "info"}, log);
  ASSERT_GT(child.port, 0);
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(child.port),
                                     grpc::InsecureChannelCredentials());
  auto stub = v1::PileService::NewStub(channel);
  const std::string session = testing::create_session(*stub, testing::support_and_lone_box());

  const auto* service =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName("adom.v1.PileService");
  ASSERT_NE(service, nullptr);
  google::protobuf::DynamicMessageFactory factory;
  int calls = 0;
  std::set<std::string> walked;
  for (int m = 0; m < service->method_count(); ++m) {
    const auto* method = service->method(m);
    const std::string path = "/adom.v1.PileService/" + method->name();
    std::vector<Path> strings;
    string_paths(method->input_type(), {}, strings);
    for (const Path& field : strings)
      for (const std::string* value : {&kForged, &kHuge, &kNotUtf8}) {
        std::unique_ptr<Message> req(factory.GetPrototype(method->input_type())->New());
        if (const auto* id = method->input_type()->FindFieldByName("session_id"))
          req->GetReflection()->SetString(req.get(), id, session);
        set_path(*req, field, 0, *value);
        const grpc::Status s = call_raw(channel, path, req->SerializePartialAsString());
        ++calls;
        const std::string what = method->name() + " " + name_of(field);
        walked.insert(what);
        EXPECT_NE(s.error_code(), StatusCode::INTERNAL) << what << ": " << s.error_message();
        EXPECT_NE(s.error_code(), StatusCode::UNKNOWN) << what << ": " << s.error_message();
        EXPECT_NE(s.error_code(), StatusCode::RESOURCE_EXHAUSTED)
            << what << " (metadata too large?): " << s.error_message();
        EXPECT_LE(s.error_message().size(), 1100u) << what;
        EXPECT_TRUE(printable(s.error_message())) << what << ": " << s.error_message();
        if (value == &kNotUtf8) {
          EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << what;
        }
      }
  }
  // The walk reached the strings that reach statuses and logs, map keys and nested ones too.
  for (const char* known :
       {"CreateSession rig.driver.camera", "CreateSession rig.driver.settings.key",
        "CreateSession rig.driver.settings.value", "CreateSession rig.recorded.recording",
        "CreateSession physics.engine", "CreateSession physics.params.key", "SelectObject selector",
        "SelectObject params.key", "WatchSession session_id", "RemoveObject session_id",
        "CloseSession session_id"})
    EXPECT_EQ(walked.count(known), 1u) << known;
  kill(child.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(testing::wait_exit(child.pid, 20.0, seconds), 0);
  std::ifstream in(log);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_LT(line.size(), 2200u) << line.substr(0, 200);
    EXPECT_NE(line.rfind("[forged]", 0), 0u) << "a forged log line: " << line;
  }
  EXPECT_GE(lines, calls);  // one line per call, none split
  std::filesystem::remove(log);
}

TEST(Untrusted, BytesThatAreNoMessageAreInvalidArgumentWithASentence) {
  testing::Child child = testing::spawn_server({});
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(child.port),
                                     grpc::InsecureChannelCredentials());
  const auto* service =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName("adom.v1.PileService");
  for (const std::string garbage : {std::string("\xff\xff\xff\xff\xff", 5),
                                    std::string("\x0a\x7f", 2), std::string("\x08", 1)}) {
    for (int m = 0; m < service->method_count(); ++m) {
      const std::string method = service->method(m)->name();
      const grpc::Status s = call_raw(channel, "/adom.v1.PileService/" + method, garbage);
      EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT)
          << method << ": " << s.error_message();
      EXPECT_NE(s.error_message().find("could not be parsed"), std::string::npos)
          << method << ": " << s.error_message();
    }
  }
  kill(child.pid, SIGKILL);
  waitpid(child.pid, nullptr, 0);
}

using testing::wait_for;
using testing::Watch;

TEST(Untrusted, TenThousandWatchStreamsCostFewerThanAHundredServerThreads) {
  constexpr int kStreams = 10000, kChannels = 100;
  testing::Child child = testing::spawn_server({});
  ASSERT_GT(child.port, 0);
  std::vector<std::unique_ptr<Stub>> stubs;
  for (int c = 0; c < kChannels; ++c) {
    grpc::ChannelArguments args;
    args.SetInt("adom.test.unique", c);  // a connection of its own
    stubs.push_back(v1::PileService::NewStub(grpc::CreateCustomChannel(
        "127.0.0.1:" + std::to_string(child.port), grpc::InsecureChannelCredentials(), args)));
  }
  const std::string session = testing::create_session(*stubs[0], testing::support_and_lone_box());
  std::atomic<int> watching{0}, closed{0}, done{0};
  std::vector<std::unique_ptr<Watch>> watches;
  for (int i = 0; i < kStreams; ++i)
    watches.push_back(
        std::make_unique<Watch>(*stubs[i % kChannels], session, watching, closed, done));
  ASSERT_TRUE(wait_for(watching, kStreams, 60)) << watching << " streams started";
  const long threads = testing::proc_status(child.pid, "Threads");
  EXPECT_LT(threads, 100) << "server threads with " << kStreams << " open streams";
  std::printf("adom-server threads with %d open watch streams: %ld\n", kStreams, threads);
  EXPECT_EQ(done, 0);
  // Closing the session reaches every stream.
  v1::CloseSessionRequest close;
  close.set_session_id(session);
  v1::CloseSessionResponse res;
  ASSERT_TRUE(rpc(*stubs[0], &Stub::CloseSession, close, res).ok());
  EXPECT_TRUE(wait_for(done, kStreams, 60)) << done << " streams ended";
  EXPECT_EQ(closed, kStreams);
  for (const auto& w : watches) EXPECT_TRUE(w->status.ok()) << w->status.error_message();
  kill(child.pid, SIGKILL);
  waitpid(child.pid, nullptr, 0);
}

TEST(Untrusted, WatchStreamsPastTheDeclaredLimitAreRefused) {
  testing::Child child = testing::spawn_server({"--max-watchers", "3"});
  auto stub = v1::PileService::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(child.port), grpc::InsecureChannelCredentials()));
  const std::string session = testing::create_session(*stub, testing::support_and_lone_box());
  std::atomic<int> watching{0}, closed{0}, done{0};
  std::vector<std::unique_ptr<Watch>> watches;
  for (int i = 0; i < 3; ++i)
    watches.push_back(std::make_unique<Watch>(*stub, session, watching, closed, done));
  ASSERT_TRUE(wait_for(watching, 3, 20));
  watches.push_back(std::make_unique<Watch>(*stub, session, watching, closed, done));
  ASSERT_TRUE(wait_for(done, 1, 20));
  EXPECT_EQ(watches.back()->status.error_code(), StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(watches.back()->status.error_message().find("3 watch streams"), std::string::npos);
  v1::GetServerInfoResponse info;
  ASSERT_TRUE(rpc(*stub, &Stub::GetServerInfo, v1::GetServerInfoRequest{}, info).ok());
  EXPECT_EQ(info.max_watchers(), 3);
  EXPECT_EQ(info.limits().max_boxes(), kMaxBoxes);
  EXPECT_EQ(info.limits().max_perceived_boxes(), kMaxPerceivedBoxes);
  EXPECT_EQ(info.limits().max_file_bytes(), kMaxFileBytes);
  kill(child.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(testing::wait_exit(child.pid, 20.0, seconds), 0);
  EXPECT_TRUE(wait_for(done, 4, 20));  // a reactor may go only after its OnDone
}

}  // namespace
}  // namespace adom
