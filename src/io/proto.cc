// SPDX-License-Identifier: Apache-2.0
#include "adom/io/proto.h"

#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "adom/limits.h"
#include "io/read_fields.h"

namespace adom::io {
namespace {

std::string read_box(const v1::Box& m, Box& b) {
  if (!m.has_id()) return "id is missing";
  b.id = m.id();
  if (!m.has_size()) return "size is missing";
  if (auto e = read_vec3(m.size(), "size", b.size); !e.empty()) return e;
  if (!m.has_pose()) return "pose is missing";
  if (!m.pose().has_position()) return "pose.position is missing";
  if (auto e = read_vec3(m.pose().position(), "pose.position", b.position); !e.empty()) return e;
  if (!m.pose().has_orientation()) return "pose.orientation is missing";
  const v1::Quaternion& q = m.pose().orientation();
  if (!q.has_w() || !q.has_x() || !q.has_y() || !q.has_z())
    return "pose.orientation needs all of w, x, y, z";
  b.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
  if (!m.has_density()) return "density is missing";
  b.density = m.density();
  return {};
}

}  // namespace

Result<Scene> from_proto(const v1::Scene& msg) {
  Scene scene;
  for (int i = 0; i < msg.objects_size(); ++i) {
    Box b;
    if (auto e = read_box(msg.objects(i), b); !e.empty())
      return Error{"objects[" + std::to_string(i) + "]: " + e};
    scene.boxes.push_back(b);
  }
  for (int i = 0; i < msg.walls_size(); ++i) {
    Plane p;
    const std::string where = "walls[" + std::to_string(i) + "]";
    if (!msg.walls(i).has_normal()) return Error{where + ": normal is missing"};
    if (auto e = read_vec3(msg.walls(i).normal(), where + ".normal", p.normal); !e.empty())
      return Error{e};
    if (!msg.walls(i).has_offset()) return Error{where + ": offset is missing"};
    p.offset = msg.walls(i).offset();
    if (msg.walls(i).has_friction()) p.friction = msg.walls(i).friction();
    scene.walls.push_back(p);
  }
  if (msg.has_friction()) scene.friction = msg.friction();
  if (msg.has_seed()) scene.seed = msg.seed();
  return scene;
}

Result<Eigen::Vector3d> point_from_proto(const v1::Vec3& v, const std::string& what) {
  if (!v.has_x() || !v.has_y() || !v.has_z()) return Error{what + " needs x, y and z"};
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

v1::Vec3 to_proto(const Eigen::Vector3d& v) {
  v1::Vec3 m;
  m.set_x(v.x());
  m.set_y(v.y());
  m.set_z(v.z());
  return m;
}

v1::Box to_proto(const Box& b) {
  v1::Box m;
  m.set_id(b.id);
  *m.mutable_size() = to_proto(b.size);
  *m.mutable_pose()->mutable_position() = to_proto(b.position);
  v1::Quaternion* q = m.mutable_pose()->mutable_orientation();
  q->set_w(b.orientation.w());
  q->set_x(b.orientation.x());
  q->set_y(b.orientation.y());
  q->set_z(b.orientation.z());
  m.set_density(b.density);
  return m;
}

v1::Contact to_proto(const Contact& c) {
  v1::Contact k;
  k.set_other(c.other);
  *k.mutable_normal() = to_proto(c.normal);
  *k.mutable_point() = to_proto(c.point);
  k.set_depth(c.depth);
  for (const Eigen::Vector3d& p : c.points) *k.add_points() = to_proto(p);
  k.set_uncertain(c.uncertain);
  return k;
}

v1::UnknownSpace to_proto(const UnknownSpace& unknown, bool cells) {
  v1::UnknownSpace m;
  m.set_resolution(unknown.resolution());
  *m.mutable_region_min() = to_proto(unknown.region().min());
  *m.mutable_region_max() = to_proto(unknown.region().max());
  const std::vector<Eigen::Vector3d> found = unknown.cells();
  m.set_volume(static_cast<double>(found.size()) * std::pow(unknown.resolution(), 3));
  if (cells)
    for (const Eigen::Vector3d& c : found) *m.add_cells() = to_proto(c);
  return m;
}

v1::HiddenEvidence evidence_of(const ObservedBox& b) {
  v1::HiddenEvidence m;
  m.set_id(b.box.id);
  m.set_supported_by_hidden(b.supported_by_hidden);
  for (const Contact& c : b.hidden_supports) *m.add_hidden_supports() = to_proto(c.point);
  m.set_may_carry_hidden(b.may_carry_hidden);
  m.set_carried_mass_bound(b.carried_mass_bound);
  for (int f : b.hidden_faces) m.add_hidden_faces(f);
  for (int f : b.touched_faces) m.add_touched_faces(f);
  m.set_pose_uncertainty(b.pose_uncertainty);
  return m;
}

v1::Scene to_proto(const Scene& scene) {
  v1::Scene msg;
  for (const Box& b : scene.boxes) *msg.add_objects() = to_proto(b);
  for (const Plane& p : scene.walls) {
    v1::Plane* m = msg.add_walls();
    *m->mutable_normal() = to_proto(p.normal);
    m->set_offset(p.offset);
    if (p.friction) m->set_friction(*p.friction);
  }
  msg.set_friction(scene.friction);
  if (scene.seed) msg.set_seed(*scene.seed);
  return msg;
}

v1::RemoveResult to_proto(int removed, const Disturbance& d) {
  v1::RemoveResult m;
  m.set_removed(removed);
  m.set_max_du(d.max_dU);
  m.set_sum_du(d.sum_dU);
  m.set_max_ds(d.max_dS);
  m.set_sum_ds(d.sum_dS);
  for (const BoxDisturbance& b : d.boxes) {
    v1::BoxDisturbance* o = m.add_objects();
    o->set_id(b.id);
    o->set_du(b.dU);
    o->set_ds(b.dS);
  }
  return m;
}

v1::PhysicsPhase to_proto(const PhysicsPhase& p) {
  v1::PhysicsPhase m;
  m.set_name(p.name);
  m.set_simulated_time(p.time);
  m.set_work(p.work);
  m.set_seconds(p.seconds);
  m.set_engine(p.engine);
  return m;
}

v1::RemoveResult to_proto(const Removal& r) {
  v1::RemoveResult m = to_proto(r.removed, r.disturbance);
  m.set_rest(r.rest);
  m.set_settle_time(r.settle_time);
  m.set_certified_drift(r.certificate.drift.distance);
  for (const PhysicsPhase& p : r.phases) *m.add_phases() = to_proto(p);
  if (r.held != 0) {
    m.set_held(r.held);
    m.set_released(r.released);
  }
  return m;
}

v1::SettleResult to_proto(const SettleOutcome& outcome, const RestCertificate& certificate) {
  v1::SettleResult m;
  m.set_rest(outcome.rest && certificate.at_rest);
  m.set_settle_time(outcome.time);
  m.set_max_speed(outcome.max_speed);
  m.set_certified_drift(certificate.drift.distance);
  *m.add_phases() = to_proto(phase("settle", outcome));
  if (outcome.rest) *m.add_phases() = to_proto(phase("certify", certificate));  // else not run
  return m;
}

v1::ContactsResult to_proto(const std::vector<BoxContacts>& contacts) {
  v1::ContactsResult m;
  for (const BoxContacts& bc : contacts) {
    v1::BoxContacts* o = m.add_objects();
    o->set_id(bc.id);
    for (const Contact& c : bc.contacts) *o->add_contacts() = to_proto(c);
  }
  return m;
}

v1::KnowledgeMode to_proto(Knowledge knowledge) {
  switch (knowledge) {
    case Knowledge::kFull:
      return v1::KNOWLEDGE_MODE_FULL;
    case Knowledge::kPartial:
      return v1::KNOWLEDGE_MODE_PARTIAL;
    case Knowledge::kPerceived:
      return v1::KNOWLEDGE_MODE_PERCEIVED;
  }
  return v1::KNOWLEDGE_MODE_UNSPECIFIED;
}

v1::SelectResult to_proto(const std::string& selector, const Observation& obs, const Selection& sel,
                          bool unknown_cells) {
  v1::SelectResult m;
  m.set_selector(selector);
  if (sel.selected) m.set_selected(*sel.selected);
  for (const ObservedBox& b : obs.boxes) m.add_observed(b.box.id);
  for (const Rank& r : sel.ranks) *m.add_ranks() = to_proto(r);
  if (sel.direction) *m.mutable_direction() = to_proto(*sel.direction);
  m.set_seconds(sel.seconds);
  m.set_knowledge(to_proto(obs.knowledge));
  if (obs.knowledge != Knowledge::kFull) *m.mutable_viewpoint() = to_proto(obs.viewpoint);
  m.set_stopped(sel.stopped);
  if (obs.unknown) *m.mutable_unknown() = to_proto(*obs.unknown, unknown_cells);
  if (obs.unknown)
    for (const ObservedBox& b : obs.boxes) *m.add_evidence() = evidence_of(b);
  for (const Eigen::Vector3d& v : obs.more_viewpoints) *m.add_more_viewpoints() = to_proto(v);
  return m;
}

v1::SelectorRank to_proto(const Rank& r) {
  v1::SelectorRank o;
  o.set_id(r.id);
  o.set_rank(r.rank);
  o.set_exact(r.exact);
  o.set_tier(r.tier);
  return o;
}

void add_params(const std::vector<ParamSpec>& specs,
                google::protobuf::RepeatedPtrField<v1::SelectorParam>* out) {
  for (const ParamSpec& p : specs) {
    v1::SelectorParam* o = out->Add();
    o->set_name(p.name);
    o->set_description(p.description);
    o->set_default_value(p.default_value);
    o->set_min(p.min);
    o->set_max(p.max);
    o->set_type(to_string(p.type));
  }
}

v1::SelectorList to_proto(const std::vector<SelectorInfo>& selectors) {
  v1::SelectorList m;
  for (const SelectorInfo& info : selectors) {
    v1::SelectorDescription* d = m.add_selectors();
    d->set_name(info.name);
    d->set_description(info.description);
    add_params(info.params, d->mutable_params());
    d->set_higher_wins(info.higher_wins);
    d->set_rank_unit(info.rank_unit);
  }
  return m;
}

v1::EngineList to_proto(const EngineRegistry& engines) {
  v1::EngineList m;
  for (const PhysicsEngine& e : engines.list()) {
    v1::EngineDescription* d = m.add_engines();
    d->set_name(e.name);
    d->set_description(e.description);
    add_params(e.params, d->mutable_params());
  }
  add_params(rest_criteria_params(), m.mutable_rest_criteria());
  *m.mutable_limits() = limits_to_proto(kMaxBoxes);
  return m;
}

v1::Limits limits_to_proto(int max_boxes) {
  v1::Limits m;
  m.set_max_boxes(max_boxes);
  m.set_max_perceived_boxes(kMaxPerceivedBoxes);
  m.set_max_file_bytes(kMaxFileBytes);
  m.set_max_unknown_cells(kMaxUnknownCells);
  m.set_max_occupancy_cells(kMaxOccupancyCells);
  return m;
}

std::string to_json(const google::protobuf::Message& msg) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(msg, &out, options);
  return out;
}

Result<bool> parse_json(std::string_view json, google::protobuf::Message& msg) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), &msg, options);
  if (status.ok()) return true;
  const std::string what = "not valid " + msg.GetTypeName() + " JSON: ";
  // Protobuf's parser says what it expected and draws a caret under an empty line; where the
  // text is not JSON at all, say where it breaks instead (nlohmann's parser counts the bytes).
  try {
    (void)nlohmann::json::parse(json.begin(), json.end());
  } catch (const nlohmann::json::parse_error& e) {
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < e.byte && i < json.size(); ++i)
      json[i] == '\n' ? (++line, column = 1) : ++column;
    const std::string full = e.what();  // "[json.exception.parse_error.101] parse error at ..."
    const size_t cause = full.find(": ", full.find("parse error"));
    return Error{what + "line " + std::to_string(line) + ", column " + std::to_string(column) +
                 ": " + (cause == std::string::npos ? full : full.substr(cause + 2))};
  } catch (const nlohmann::json::exception&) {
    // Well-formed text nlohmann will not hold (a number beyond a double): protobuf's words stand.
  }
  const std::string message(status.message());
  return Error{what + message.substr(0, message.find('\n'))};
}

Result<RemovalPlayback> from_proto(const v1::PoseRecording& msg) {
  RemovalPlayback out;
  out.removed = msg.removed();
  auto before = from_proto(msg.before());
  if (!before) return Error{"the recording's pile before the removal: " + before.error()};
  out.before = std::move(before).value();
  for (const v1::PoseFrame& f : msg.frames()) {
    auto scene = from_proto(f.scene());
    if (!scene)
      return Error{"the recording's frame at " + std::to_string(f.sim_time()) +
                   " s: " + scene.error()};
    out.frames.push_back({f.sim_time(), std::move(scene->boxes)});
  }
  return out;
}

Result<RemovalPlayback> load_removal_playback(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return Error{text.error()};
  v1::PoseRecording recording;
  if (auto parsed = parse_json(*text, recording); !parsed)
    return Error{path + ": " + parsed.error()};
  auto playback = from_proto(recording);
  if (!playback) return Error{path + ": " + playback.error()};
  return playback;
}

}  // namespace adom::io
