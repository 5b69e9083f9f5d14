// SPDX-License-Identifier: Apache-2.0
#pragma once
// A gRPC client that never reads its call: raw HTTP/2 over a loopback socket whose streams start
// with a window of 0 (SETTINGS_INITIAL_WINDOW_SIZE) and never get a WINDOW_UPDATE, so the server
// can send no message on them at all. A thread answers the server's SETTINGS and PINGs, so the
// connection itself stays healthy: only the call is stuck, as with a client that stopped reading.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace adom::testing {

class SilentClient {
 public:
  /// Connects to 127.0.0.1:`port` and starts `method` ("/adom.v1.PileService/WatchSession")
  /// with one request message, `request` (its serialised bytes).
  SilentClient(int port, const std::string& method, const std::string& request) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return;
    std::string out = "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n";
    out += frame(kSettings, 0, 0, std::string("\x00\x04\x00\x00\x00\x00", 6));  // window 0
    std::string headers;
    for (const auto& [name, value] : {std::pair<std::string, std::string>{":method", "POST"},
                                      {":scheme", "http"},
                                      {":path", method},
                                      {":authority", "127.0.0.1"},
                                      {"content-type", "application/grpc"},
                                      {"te", "trailers"}})
      headers += std::string(1, '\0') + literal(name) + literal(value);  // literal, new name
    out += frame(kHeaders, kEndHeaders, 1, headers);
    std::string message(5, '\0');
    const uint32_t n = htonl(static_cast<uint32_t>(request.size()));
    message.replace(1, 4, reinterpret_cast<const char*>(&n), 4);
    out += frame(kData, kEndStream, 1, message + request);
    connected_ = send_all(out);
    reader_ = std::thread([this] { answer_control_frames(); });
  }
  ~SilentClient() {
    if (fd_ >= 0) shutdown(fd_, SHUT_RDWR);
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) close(fd_);
  }
  SilentClient(const SilentClient&) = delete;
  SilentClient& operator=(const SilentClient&) = delete;

  bool connected() const { return connected_; }
  /// Bytes of DATA the server managed to send on the call (0 while its window is 0).
  long data_bytes() const { return data_bytes_; }
  /// Whether the server ended the call (RST_STREAM, or HEADERS with END_STREAM: trailers).
  bool call_ended() const { return call_ended_; }

 private:
  static constexpr uint8_t kData = 0, kHeaders = 1, kRstStream = 3, kSettings = 4, kPing = 6;
  static constexpr uint8_t kEndStream = 1, kEndHeaders = 4, kAck = 1;

  static std::string frame(uint8_t type, uint8_t flags, uint32_t stream,
                           const std::string& payload) {
    std::string f;
    const uint32_t n = static_cast<uint32_t>(payload.size());
    f += static_cast<char>(n >> 16), f += static_cast<char>(n >> 8), f += static_cast<char>(n);
    f += static_cast<char>(type), f += static_cast<char>(flags);
    f += static_cast<char>(stream >> 24), f += static_cast<char>(stream >> 16);
    f += static_cast<char>(stream >> 8), f += static_cast<char>(stream);
    return f + payload;
  }
  // An HPACK string literal (no Huffman coding); the names and values here are all < 127 bytes.
  static std::string literal(const std::string& s) {
    return std::string(1, static_cast<char>(s.size())) + s;
  }
  bool send_all(const std::string& bytes) {
    std::lock_guard lock(write_mutex_);
    for (size_t sent = 0; sent < bytes.size();) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<size_t>(n);
    }
    return true;
  }
  bool read_all(char* into, size_t n) {
    for (size_t got = 0; got < n;) {
      const ssize_t r = ::recv(fd_, into + got, n - got, 0);
      if (r <= 0) return false;
      got += static_cast<size_t>(r);
    }
    return true;
  }
  void answer_control_frames() {
    unsigned char head[9];
    while (read_all(reinterpret_cast<char*>(head), 9)) {
      const size_t length = (size_t{head[0]} << 16) | (size_t{head[1]} << 8) | head[2];
      const uint8_t type = head[3], flags = head[4];
      std::string payload(length, '\0');
      if (!read_all(payload.data(), length)) return;
      if (type == kSettings && !(flags & kAck)) send_all(frame(kSettings, kAck, 0, ""));
      if (type == kPing && !(flags & kAck)) send_all(frame(kPing, kAck, 0, payload));
      if (type == kData) data_bytes_ += static_cast<long>(length);
      if (type == kRstStream || (type == kHeaders && (flags & kEndStream))) call_ended_ = true;
    }
  }

  int fd_ = -1;
  bool connected_ = false;
  std::mutex write_mutex_;
  std::thread reader_;
  std::atomic<long> data_bytes_{0};
  std::atomic<bool> call_ended_{false};
};

}  // namespace adom::testing
