// SPDX-License-Identifier: Apache-2.0
// Hidden-support inference: what the unknown space says about each observed box.
// - supported_by_hidden: the box cannot stand on the contacts its sensor saw (a linear program,
//   statics.h), so unseen bodies hold it; they can only be where its faces border unknown space,
//   and the same program, given pushes there, says at which of those points.
// - may_carry_hidden: an upper or side face borders enough unknown room for an unseen box to
//   rest against it; the unknown volume beside those faces at the box's density bounds its mass.
// - touched_faces: an upper or side face has, just outside it, a surface the sensor saw but did
//   not recognise as a box.
#include <algorithm>

#include "adom/observation.h"
#include "adom/statics.h"

namespace adom {
namespace {

// Points spread over face `face` (3 x 3, inset from its edges) that border unknown space.
std::vector<Eigen::Vector3d> points_bordering_unknown(const UnknownSpace& unknown, const Box& box,
                                                      int face) {
  const int axis = face / 2, a = (axis + 1) % 3, b = (axis + 2) % 3;
  const Eigen::Matrix3d R = box.rotation();
  const Eigen::Vector3d h = box.half_size(), n = face_normal(box, face);
  std::vector<Eigen::Vector3d> out;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) {
      const Eigen::Vector3d p =
          box.position + h[axis] * n + 0.8 * (i * h[a] * R.col(a) + j * h[b] * R.col(b));
      if (unknown.unknown(p + unknown.resolution() * n)) out.push_back(p);
    }
  return out;
}

void infer_support(const Observation& obs, ObservedBox& ob, const HiddenOptions& options) {
  const Box& box = ob.box;
  const std::vector<StaticBody> body{{box.position, box.mass(), box.half_size().norm()}};
  std::vector<PointContact> seen;
  for (const Contact& c : ob.contacts)
    for (const Eigen::Vector3d& p : c.points)
      seen.push_back({0, -1, p, -c.normal, obs.friction_with(c.other)});
  const double weight = box.mass() * kGravity;
  if (unheld_load(body, seen).load <= options.balance_tolerance * weight) return;
  ob.supported_by_hidden = true;
  std::vector<PointContact> with_hidden = seen;
  std::vector<Eigen::Vector3d> normals;
  for (int face = 0; face < 6; ++face)
    for (const Eigen::Vector3d& p : points_bordering_unknown(*obs.unknown, box, face)) {
      with_hidden.push_back({0, -1, p, -face_normal(box, face), obs.friction});
      normals.push_back(face_normal(box, face));
    }
  const UnheldLoad held = unheld_load(body, with_hidden);
  for (size_t k = seen.size(); k < with_hidden.size(); ++k)
    if (held.normal[k] > 1e-3 * weight) {
      Contact c;
      c.other = kUnseenId;
      c.normal = normals[k - seen.size()];
      c.point = with_hidden[k].point;
      c.points = {c.point};
      ob.hidden_supports.push_back(std::move(c));
    }
}

void infer_load(const Observation& obs, ObservedBox& ob, const HiddenOptions& options) {
  for (int face = 0; face < 6; ++face) {
    if (face_normal(ob.box, face).z() < -options.up_tolerance) continue;  // a bottom face
    const double room = unknown_beside(*obs.unknown, ob.box, face, options.reach);
    if (room < options.min_volume) continue;
    ob.may_carry_hidden = true;
    ob.hidden_faces.push_back(face);
    ob.carried_mass_bound += room * ob.box.density;
  }
}

// A seen surface it did not recognise within `touch_cells` cells outside an upper or side face (and
// within the face's extent grown by as much): a body rests or leans on it there. Surfaces
// within a cell of a wall are the wall's.
void infer_touch(const Observation& obs, ObservedBox& ob, const HiddenOptions& options) {
  const Box& box = ob.box;
  const Eigen::Matrix3d R = box.rotation();
  const Eigen::Vector3d h = box.half_size();
  const double cell = obs.unknown->resolution(), reach = options.touch_cells * cell;
  bool bottom[6], touched[6] = {};
  for (int face = 0; face < 6; ++face)
    bottom[face] = face_normal(box, face).z() < -options.up_tolerance;
  for (const Eigen::Vector3d& p : obs.unknown->unrecognised_surface()) {
    const Eigen::Vector3d local = R.transpose() * (p - box.position);
    if ((local.cwiseAbs() - h).maxCoeff() > reach) continue;
    if (std::any_of(obs.walls.begin(), obs.walls.end(),
                    [&](const Plane& w) { return std::abs(w.normal.dot(p) - w.offset) < cell; }))
      continue;
    for (int face = 0; face < 6; ++face) {
      const int axis = face / 2;
      const double out = (face % 2 == 0 ? local[axis] : -local[axis]) - h[axis];
      touched[face] |= !bottom[face] && out > 0.0 && out <= reach;
    }
  }
  for (int face = 0; face < 6; ++face)
    if (touched[face]) ob.touched_faces.push_back(face);
}

}  // namespace

int occlusion_risk(const ObservedBox& box) {
  constexpr double kUpperFace = 0.5;  // cos 60 deg
  auto upper = [&](const std::vector<int>& faces) {
    return std::any_of(faces.begin(), faces.end(),
                       [&](int face) { return face_normal(box.box, face).z() > kUpperFace; });
  };
  if (upper(box.touched_faces)) return 2;
  return box.supported_by_hidden || upper(box.hidden_faces) ? 1 : 0;
}

std::string HiddenOptions::invalid_reason() const {
  if (!(reach > 0.0 && reach <= 1.0)) return "the hidden reach must be in (0, 1] m";
  if (!(min_volume >= 0.0 && min_volume <= 1.0))
    return "the hidden minimum volume must be in [0, 1] m^3";
  if (!(balance_tolerance >= 0.0 && balance_tolerance <= 1.0))
    return "the balance tolerance must be in [0, 1] of a box's weight";
  if (!(up_tolerance >= 0.0 && up_tolerance <= 1.0))
    return "the hidden up tolerance must be in [0, 1]";
  if (!(touch_cells >= 0.0 && touch_cells <= 10.0))
    return "the touch reach must be in [0, 10] cells";
  return "";
}

void infer_hidden(Observation& observation, const HiddenOptions& options) {
  if (!observation.unknown) return;
  for (ObservedBox& ob : observation.boxes) {
    infer_support(observation, ob, options);
    infer_load(observation, ob, options);
    infer_touch(observation, ob, options);
  }
}

}  // namespace adom
