// SPDX-License-Identifier: Apache-2.0
#include "session.h"

#include <random>

#include "adom/quote.h"

namespace adom::server {

void EventQueue::push(const v1::WatchSessionResponse& event) {
  if (events_.size() >= kMaxQueued) {
    auto pose = std::find_if(events_.begin(), events_.end(), [](const auto& e) {
      return e.kind() == v1::SESSION_EVENT_KIND_POSES;
    });
    if (pose != events_.end())
      events_.erase(pose);
    else if (event.kind() == v1::SESSION_EVENT_KIND_POSES)
      return;
  }
  events_.push_back(event);
}

bool EventQueue::pop(v1::WatchSessionResponse& event) {
  if (events_.empty()) return false;
  event = std::move(events_.front());
  events_.pop_front();
  return true;
}

double Session::idle_seconds() const {
  return std::chrono::duration<double>(Clock::now().time_since_epoch() -
                                       Clock::duration(last_used.load()))
      .count();
}

void Session::publish(const v1::WatchSessionResponse& event) {
  std::lock_guard lock(watchers_mutex_);
  std::erase_if(watchers_, [](const auto& w) { return w.expired(); });
  for (const auto& w : watchers_)
    if (auto q = w.lock()) q->push(event);
}

void Session::watch(const std::shared_ptr<Watcher>& watcher) {
  std::lock_guard lock(watchers_mutex_);
  std::erase_if(watchers_, [](const auto& w) { return w.expired(); });
  watchers_.push_back(watcher);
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

void SessionStore::close_locked(std::map<std::string, std::shared_ptr<Session>>::iterator it) {
  it->second->closed = true;
  v1::WatchSessionResponse bye;
  bye.set_kind(v1::SESSION_EVENT_KIND_CLOSED);
  bye.set_sim_time(it->second->sim_clock);
  it->second->publish(bye);
  sessions_.erase(it);
}

grpc::Status SessionStore::close(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return {grpc::StatusCode::NOT_FOUND, "no session " + quoted(id)};
  close_locked(it);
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
    if (s.idle_seconds() > static_cast<double>(idle_expiry_.count()) && s.busy.try_lock()) {
      s.busy.unlock();
      close_locked(it), ++n;
    }
    it = next;
  }
  return n;
}

void SessionStore::close_all() {
  std::lock_guard lock(mutex_);
  while (!sessions_.empty()) close_locked(sessions_.begin());
}

}  // namespace adom::server
