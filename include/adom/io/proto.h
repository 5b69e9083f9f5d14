// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one boundary between generated protobuf types and the core's plain structs. Used by the
// scene files, the CLI's JSON output and the gRPC server.

#include <google/protobuf/message.h>

#include <string>

#include "adom/contacts.h"
#include "adom/observation.h"
#include "adom/physics.h"
#include "adom/removal.h"
#include "adom/result.h"
#include "adom/scene.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"
#include "adom/v1/results.pb.h"
#include "adom/v1/scene.pb.h"
#include "adom/view_page.h"

namespace adom::io {

/// Reports the first missing field; does not check physics (see invalid_scene_reason).
Result<Scene> from_proto(const v1::Scene& msg);
/// A recorded removal as adom view plays it; fails on a frame that is not a scene.
Result<RemovalPlayback> from_proto(const v1::PoseRecording& msg);
/// A PoseRecording file (`adom remove --record-poses`, `adom-client watch --record-poses`) read,
/// parsed and converted; the error names the file.
Result<RemovalPlayback> load_removal_playback(const std::string& path);
/// from_proto, then every rule of a scene file (scene_io.h): the one way a Scene enters.
Result<Scene> validated_scene(const v1::Scene& msg, const SceneLimits& limits = {});
v1::Scene to_proto(const Scene& scene);
v1::Vec3 to_proto(const Eigen::Vector3d& v);
/// A point a request must give whole (a viewpoint): fails with "`what` needs x, y and z".
Result<Eigen::Vector3d> point_from_proto(const v1::Vec3& v, const std::string& what);
v1::KnowledgeMode to_proto(Knowledge knowledge);
v1::Box to_proto(const Box& box);
v1::Contact to_proto(const Contact& contact);

v1::RemoveResult to_proto(const Removal& removal);
/// Only the disturbance (a hardware removal measured between two observations: no settle).
v1::RemoveResult to_proto(int removed, const Disturbance& disturbance);
v1::SettleResult to_proto(const SettleOutcome& outcome, const RestCertificate& certificate);
v1::PhysicsPhase to_proto(const PhysicsPhase& phase);
v1::EngineList to_proto(const EngineRegistry& engines);
/// limits.h as reported (`adom engines`, GetServerInfo), with a front end's own box limit.
v1::Limits limits_to_proto(int max_boxes);
v1::ContactsResult to_proto(const std::vector<BoxContacts>& contacts);
/// With the observation's unknown space (its cells when `unknown_cells`) and hidden evidence.
v1::SelectResult to_proto(const std::string& selector, const Observation& obs, const Selection& sel,
                          bool unknown_cells = false);
/// The unknown space's region and volume, and its cells when `cells`.
v1::UnknownSpace to_proto(const UnknownSpace& unknown, bool cells);
/// What the unknown space implies for the box.
v1::HiddenEvidence evidence_of(const ObservedBox& box);
v1::SelectorList to_proto(const std::vector<SelectorInfo>& selectors);
v1::SelectorRank to_proto(const Rank& rank);
/// Each ParamSpec appended to `out` (selectors', engines' and planners' parameters).
void add_params(const std::vector<ParamSpec>& specs,
                google::protobuf::RepeatedPtrField<v1::SelectorParam>* out);

/// Protobuf JSON, indented, with zero-valued fields printed so scripts always find their keys.
std::string to_json(const google::protobuf::Message& msg);
/// Strict protobuf JSON parse: unknown fields are errors.
Result<bool> parse_json(std::string_view json, google::protobuf::Message& msg);

}  // namespace adom::io
