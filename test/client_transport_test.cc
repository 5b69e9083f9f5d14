// SPDX-License-Identifier: Apache-2.0
// Transport mistakes read as our sentence first, with no gRPC log dump before it (issue 34): a
// plaintext client against a TLS server, a --tls-ca that holds no certificate, nothing
// listening, and a server started on a port in use.

#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>

#include "test_utilities/cli_run.h"
#include "test_utilities/server_process.h"

namespace adom {
namespace {

// gRPC's own log lines start with a severity letter and the date: "E1220 07:27:59.64 ...".
bool has_grpc_dump(const std::string& err) {
  for (size_t at = 0; at < err.size(); at = err.find('\n', at) + 1) {
    if (err.compare(at, 1, "E") == 0 && at + 5 < err.size() && std::isdigit(err[at + 1]))
      return true;
    if (err.find('\n', at) == std::string::npos) break;
  }
  return err.find("chttp2") != std::string::npos;
}

TEST(ClientTransport, TlsAndPortMistakesAreOurSentences) {
  const auto dir = testing::scratch();
  const std::string cert = (dir / "cert.pem").string(), key = (dir / "key.pem").string();
  const auto made = testing::run(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=localhost -addext "
      "subjectAltName=IP:127.0.0.1 -keyout " +
      key + " -out " + cert);
  ASSERT_EQ(made.code, 0) << made.err;
  const testing::Child server = testing::spawn_server({"--tls-cert", cert, "--tls-key", key});
  ASSERT_GT(server.port, 0);
  const std::string address = "127.0.0.1:" + std::to_string(server.port);
  const std::string client = std::string(ADOM_CLIENT) + " --server " + address + " ";

  const auto plain = testing::run(client + "info");
  EXPECT_EQ(plain.code, 1) << plain.err;  // UNAVAILABLE
  EXPECT_EQ(plain.err.rfind("adom-client: GetServerInfo failed: the server at " + address +
                                " closed the connection: if it serves TLS, give --tls-ca",
                            0),
            0u)
      << plain.err;
  EXPECT_FALSE(has_grpc_dump(plain.err)) << plain.err;

  const std::string bad_ca = (dir / "not-a-ca.pem").string();
  ASSERT_TRUE(write_text_file(bad_ca, "garbage\n"));
  const auto bad = testing::run(client + "--tls-ca " + bad_ca + " info");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_EQ(bad.err, "adom-client: --tls-ca " + bad_ca + " holds no PEM certificate\n");

  const auto good = testing::run(client + "--tls-ca " + cert + " info");
  EXPECT_EQ(good.code, 0) << good.err;

  const auto taken = testing::run(std::string(ADOM_SERVER) + " --listen " + address);
  EXPECT_EQ(taken.code, 2) << taken.err;
  EXPECT_EQ(taken.err.rfind("adom-server: cannot listen on " + address, 0), 0u) << taken.err;
  EXPECT_FALSE(has_grpc_dump(taken.err)) << taken.err;

  const auto nobody = testing::run(std::string(ADOM_CLIENT) + " --server 127.0.0.1:1 info");
  EXPECT_EQ(nobody.code, 1) << nobody.err;
  EXPECT_NE(nobody.err.find("nothing listens at 127.0.0.1:1"), std::string::npos) << nobody.err;
  testing::stop_server(server);
}

}  // namespace
}  // namespace adom

namespace adom {
namespace {

// The log credits a plug-in with the drivers it added, not the built-in ones (issue 34).
TEST(PluginLog, ADriverPluginIsCreditedWithItsOwnDriversOnly) {
  const std::string log = (testing::scratch() / "server.log").string();
  const testing::Child server =
      testing::spawn_server({"--plugin-dir", ADOM_PLUGIN_DIR, "--log-level", "info"}, log);
  ASSERT_GT(server.port, 0);
  testing::stop_server(server);
  const auto text = read_text_file(log);
  ASSERT_TRUE(text) << text.error();
  EXPECT_NE(text->find("one_box_camera.so: cameras [one_box], arms []"), std::string::npos)
      << *text;
}

}  // namespace
}  // namespace adom
