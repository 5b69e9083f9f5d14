// SPDX-License-Identifier: Apache-2.0
#include "connection.h"

#include <cctype>
#include <chrono>
#include <iterator>
#include <stdexcept>

#include "adom/bearer_token.h"
#include "adom/exit_codes.h"
#include "adom/scene_io.h"

namespace adom::client {
namespace {

std::string need_file(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) throw std::runtime_error(text.error());
  return *text;
}

}  // namespace

const char* status_name(grpc::StatusCode code) {
  for (const FailureKind& k : kFailureKinds)
    if (k.grpc_code == static_cast<int>(code)) return k.grpc_name;
  return "UNKNOWN";
}

std::string failure_sentence(const CallFailed& f, const Options& o) {
  const std::string& detail = f.status.error_message();
  std::string cause;
  if (f.status.error_code() == grpc::StatusCode::UNAVAILABLE) {
    if (detail.find("Connection refused") != std::string::npos)
      cause = "nothing listens at " + o.server + "; ";
    else if (detail.find("Socket closed") != std::string::npos && o.tls_ca.empty())
      cause = "the server at " + o.server +
              " closed the connection: if it serves TLS, give --tls-ca with its CA; ";
    else if (detail.find("handshake") != std::string::npos ||
             detail.find("SSL") != std::string::npos)
      cause = "the TLS handshake with " + o.server + " failed (--tls-ca, the server's name); ";
  }
  return "adom-client: " + f.what + " failed: " + cause + detail + " (" +
         status_name(f.status.error_code()) + ")";
}

int exit_code_of(grpc::StatusCode code) { return exit_code_of_grpc(static_cast<int>(code)); }

Connection::Connection(const Options& o) : o_(o) {
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
  if (!o.tls_ca.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = need_file(o.tls_ca);
    // gRPC would only log that it loaded no root certificate, then fail every call as
    // "empty address list".
    if (ssl.pem_root_certs.find("-----BEGIN CERTIFICATE-----") == std::string::npos)
      throw std::runtime_error("--tls-ca " + o.tls_ca + " holds no PEM certificate");
    creds = grpc::SslCredentials(ssl);
  }
  if (!o.token_file.empty()) {
    token_ = need_file(o.token_file);
    while (!token_.empty() && std::isspace(static_cast<unsigned char>(token_.back())))
      token_.pop_back();
    if (auto why = bearer_token_problem(token_); !why.empty())
      throw std::invalid_argument("--token-file " + o.token_file + ": " + why);
  }
  channel_ = grpc::CreateChannel(o.server, creds);
  stub_ = v1::PileService::NewStub(channel_);
}

void Connection::prepare(grpc::ClientContext& ctx) const {
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<long>(o_.timeout * 1000)));
  if (!token_.empty()) ctx.AddMetadata("authorization", "Bearer " + token_);
}

}  // namespace adom::client
