// SPDX-License-Identifier: Apache-2.0
#include "session.h"

#include <random>

#include "adom/quote.h"

namespace adom::server {

double Session::idle_seconds() const {
  return std::chrono::duration<double>(Clock::now().time_since_epoch() -
                                       Clock::duration(last_used.load()))
      .count();
}

double Session::advance_clock(double at) {
  std::lock_guard lock(watchers_mutex_);
  if (at > sim_clock) sim_clock = at;
  return sim_clock;
}

void Session::publish(v1::WatchSessionResponse event, std::optional<double> at) {
  std::lock_guard lock(watchers_mutex_);
  if (at && *at > sim_clock) sim_clock = *at;
  event.set_sim_time(sim_clock);
  std::erase_if(watchers_, [](const auto& w) { return w.expired(); });
  const bool last = event.kind() == v1::SESSION_EVENT_KIND_CLOSED;
  for (const auto& w : watchers_)
    if (auto stream = w.lock()) stream->send(event, last);
}

void Session::watch(const std::shared_ptr<WatchStream>& stream,
                    const std::function<v1::WatchSessionResponse()>& first) {
  std::lock_guard lock(watchers_mutex_);
  v1::WatchSessionResponse event = first();
  event.set_sim_time(sim_clock);
  const bool last = event.kind() == v1::SESSION_EVENT_KIND_CLOSED;
  stream->send(event, last);
  std::erase_if(watchers_, [](const auto& w) { return w.expired(); });
  if (!last) watchers_.push_back(stream);
}

bool Session::watched() {
  std::lock_guard lock(watchers_mutex_);
  std::erase_if(watchers_, [](const auto& w) { return w.expired(); });
  return !watchers_.empty();
}

grpc::Status SessionStore::insert_locked(std::shared_ptr<Session>& out) {
  if (static_cast<int>(sessions_.size()) >= max_sessions_)
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, "the server holds its maximum of " +
                                                      std::to_string(max_sessions_) +
                                                      " sessions; close one first"};
  // Ids are not guessable from one another: a counter for uniqueness plus random bits.
  static thread_local std::mt19937_64 random{std::random_device{}()};
  char id[40];
  std::snprintf(id, sizeof id, "s%llu-%08llx", static_cast<unsigned long long>(next_id_++),
                static_cast<unsigned long long>(random() & 0xffffffffu));
  out->id = id;
  out->touch();
  sessions_[out->id] = out;
  return grpc::Status::OK;
}

grpc::Status SessionStore::add(std::unique_ptr<Pile> pile, Scene scene, v1::Backend backend,
                               std::shared_ptr<Session>& out) {
  auto made = std::make_shared<Session>();
  made->backend = backend;
  made->engine = pile->physics().engine;
  made->unchangeable = pile->unchangeable_reason();
  made->pile = std::move(pile);
  made->scene = std::move(scene);
  std::lock_guard lock(mutex_);
  if (grpc::Status s = insert_locked(made); !s.ok()) return s;
  out = std::move(made);
  return grpc::Status::OK;
}

grpc::Status SessionStore::reserve(v1::Backend backend, std::string engine,
                                   std::shared_ptr<Session>& out) {
  auto made = std::make_shared<Session>();
  made->backend = backend;
  made->engine = std::move(engine);
  made->generating = true;
  made->busy.lock();
  std::lock_guard lock(mutex_);
  if (grpc::Status s = insert_locked(made); !s.ok()) {
    made->busy.unlock();
    return s;
  }
  out = std::move(made);
  return grpc::Status::OK;
}

grpc::Status SessionStore::find(const std::string& id, std::shared_ptr<Session>& out) {
  std::lock_guard lock(mutex_);
  auto it = sessions_.find(id);
  if (it == sessions_.end())
    return {grpc::StatusCode::NOT_FOUND, "no session " + quoted(id) + " (closed or expired?)"};
  out = it->second;
  out->touch();
  return grpc::Status::OK;
}

void SessionStore::close_locked(std::map<std::string, std::shared_ptr<Session>>::iterator it,
                                const std::string& reason) {
  it->second->closed = true;
  v1::WatchSessionResponse bye;
  bye.set_kind(v1::SESSION_EVENT_KIND_CLOSED);
  bye.set_reason(reason);
  it->second->publish(bye);
  sessions_.erase(it);
}

grpc::Status SessionStore::close(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return {grpc::StatusCode::NOT_FOUND, "no session " + quoted(id)};
  close_locked(it, "closed by CloseSession");
  return grpc::Status::OK;
}

std::vector<std::shared_ptr<Session>> SessionStore::list() {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<Session>> out;
  for (const auto& [id, s] : sessions_) out.push_back(s);
  return out;
}

int SessionStore::expire_idle() {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    auto next = std::next(it);
    // A session with a call running is in use, however long the call takes.
    Session& s = *it->second;
    const long life = s.idle_expiry > 0 ? s.idle_expiry.load() : idle_expiry_.count();
    if (s.idle_seconds() > static_cast<double>(life) && s.busy.try_lock()) {
      s.busy.unlock();
      close_locked(it, "expired: no call for " + std::to_string(life) + " s"), ++n;
    }
    it = next;
  }
  return n;
}

void SessionStore::close_all() {
  std::lock_guard lock(mutex_);
  while (!sessions_.empty()) close_locked(sessions_.begin(), "the server is stopping");
}

}  // namespace adom::server
