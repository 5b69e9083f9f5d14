// SPDX-License-Identifier: Apache-2.0
#include "requests.h"

#include <CLI/CLI.hpp>
#include <stdexcept>

#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/params.h"
#include "adom/rig_drivers.h"
#include "adom/scene_io.h"

namespace adom::client {
namespace {

v1::Vec3 vec3_of(const std::vector<double>& v, const char* flag) {
  if (v.size() != 3) throw CLI::ValidationError(flag, "takes x,y,z");
  return io::to_proto(Eigen::Vector3d(v[0], v[1], v[2]));
}

v1::DimensionTable table_of(const Options& o, const char* needs) {
  if (o.table_path.empty())
    throw CLI::ValidationError("--table", std::string(needs) + " need their dimension table");
  auto table = io::load_dimension_table(o.table_path);
  if (!table) throw std::runtime_error(table.error());
  return io::to_proto(*table);
}

// The session's rig, for --backend hardware: recorded frames, driver plug-ins' camera and arm,
// or a simulated camera and arm.
void set_rig(v1::CreateSessionRequest& req, const Options& o) {
  req.set_backend(v1::BACKEND_HARDWARE);
  if (!o.recording.empty() && !o.driver.empty())
    throw CLI::ValidationError("--driver", "give either --recording or --driver, not both");
  if (!o.recording.empty()) {
    req.mutable_rig()->mutable_recorded()->set_recording(o.recording);
    *req.mutable_rig()->mutable_recorded()->mutable_table() = table_of(o, "recorded frames");
    return;
  }
  if (!o.driver.empty()) {
    v1::DriverRig* rig = req.mutable_rig()->mutable_driver();
    rig->set_camera(o.driver);
    rig->set_arm(o.arm);
    DriverSettings settings;
    for (const std::string& p : o.driver_params)
      if (auto added = add_driver_setting(p, settings); !added)
        throw CLI::ValidationError("--driver-param", added.error());
    rig->mutable_settings()->insert(settings.begin(), settings.end());
    *rig->mutable_table() = table_of(o, "a driver's boxes");
    req.mutable_rig()->set_refine_poses(o.refine_poses);
    return;
  }
  v1::SimulatedRig* rig = req.mutable_rig()->mutable_simulated();
  if (!o.viewpoint.empty()) *rig->mutable_viewpoint() = vec3_of(o.viewpoint, "--viewpoint");
  for (const std::vector<double>& v : o.more_cameras)
    *rig->add_more_viewpoints() = vec3_of(v, "--more-camera");
  rig->set_depth_noise(o.depth_noise);
  req.mutable_rig()->set_refine_poses(o.refine_poses);
}

}  // namespace

v1::Knowledge knowledge_of(const Options& o) {
  v1::Knowledge k;
  if (o.knowledge == "full")
    k.set_mode(v1::KNOWLEDGE_MODE_FULL);
  else if (o.knowledge == "partial")
    k.set_mode(v1::KNOWLEDGE_MODE_PARTIAL);
  else if (o.knowledge == "perceived")
    k.set_mode(v1::KNOWLEDGE_MODE_PERCEIVED);
  else if (!o.knowledge.empty())
    throw CLI::ValidationError("--knowledge",
                               "takes full, partial or perceived, not '" + o.knowledge + "'");
  if (!o.viewpoint.empty()) *k.mutable_viewpoint() = vec3_of(o.viewpoint, "--viewpoint");
  k.set_hidden_contacts_known(o.hidden_contacts_known);
  return k;
}

v1::CreateSessionRequest create_request(const Options& o) {
  v1::CreateSessionRequest req;
  if (o.backend != "hardware" && (!o.driver.empty() || !o.recording.empty()))
    throw CLI::ValidationError(o.driver.empty() ? "--recording" : "--driver",
                               "is for --backend hardware");
  if (o.backend == "hardware") set_rig(req, o);
  if (!o.recording.empty() || !o.driver.empty()) {
    // the recording, or the driver's camera, is the pile
  } else if (!o.scene_path.empty()) {
    auto scene = load_scene(o.scene_path);
    if (!scene) throw std::runtime_error(scene.error());
    *req.mutable_scene() = io::to_proto(*scene);
    req.set_strict(o.strict);
  } else {
    req.mutable_generator()->set_seed(o.seed);
    req.mutable_generator()->set_objects(o.objects);
    for (const std::string& e : o.certify_engines) req.mutable_generator()->add_certify_engines(e);
    req.mutable_generator()->set_drop_engine(o.drop_engine);
    if (o.certify_creep) req.mutable_generator()->set_certify_creep(*o.certify_creep);
  }
  if (!o.engine.empty()) req.mutable_physics()->set_engine(o.engine);
  for (const auto& [k, v] : key_values(o.physics, "--physics"))
    (*req.mutable_physics()->mutable_params())[k] = v;
  req.set_idle_expiry_seconds(o.idle_expiry);
  return req;
}

v1::SelectObjectRequest select_request(const Options& o, const std::string& session) {
  v1::SelectObjectRequest req;
  req.set_session_id(session);
  req.set_selector(o.selector);
  *req.mutable_knowledge() = knowledge_of(o);
  for (const auto& [k, v] : key_values(o.params, "--param")) (*req.mutable_params())[k] = v;
  return req;
}

ParamValues key_values(const std::vector<std::string>& texts, const char* flag) {
  ParamValues values;
  for (const std::string& t : texts)
    if (auto r = parse_param(t, values); !r) throw CLI::ValidationError(flag, r.error());
  return values;
}

}  // namespace adom::client
