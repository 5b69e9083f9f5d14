// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a robot's sensor can know about a pile. A selector sees only an Observation, never the
// Scene it came from.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "adom/camera.h"
#include "adom/contacts.h"
#include "adom/perception.h"
#include "adom/result.h"
#include "adom/scene.h"
#include "adom/unknown_space.h"

namespace adom {

enum class Knowledge {
  kFull,       // every box, its true pose, size, density and contacts
  kPartial,    // one viewpoint: only boxes with >= min_visible_vertices visible vertices
  kPerceived,  // one rendered RGB-D frame from the viewpoint, boxes found by their markers
};

const char* to_string(Knowledge k);
Result<Knowledge> knowledge_from_string(const std::string& name);

/// How the unknown space is read for hidden supports and hidden loads (docs/unknown-space.md).
struct HiddenOptions {
  double reach = 0.3;               // m: the slab beside a face in which an unseen box could rest
  double min_volume = 0.004;        // m^3: unknown room in that slab that could hold part of a box
  double balance_tolerance = 0.01;  // of the box's weight: unheld load still called balanced
  double up_tolerance = 0.05;       // a face normal with z below -this is a bottom face
  // Unknown-space cells: a seen surface it did not recognise this close to a face touches it.
  double touch_cells = 2.0;
  std::string invalid_reason() const;
};

struct ObserveOptions {
  Knowledge knowledge = Knowledge::kFull;
  std::optional<Eigen::Vector3d> viewpoint;  // camera position, m; default_viewpoint() if empty
  // Partial and perceived knowledge: further views of the same pile, fused into one observation
  // (a box seen in several appears once; unknown is what no view has seen).
  std::vector<Eigen::Vector3d> more_viewpoints;
  int min_visible_vertices = 5;                         // of 8; the paper's observability rule
  double contact_tolerance = kDefaultContactTolerance;  // m
  // Partial knowledge: whether an observed box's contacts with hidden boxes are known (a contact
  // sensor or the simulator supplying them, one reading of the paper) or unknown (camera only, the
  // default). docs/selectors.md.
  bool hidden_contacts_known = false;
  // Perceived knowledge: the simulated camera at the viewpoint and what perception makes of its
  // frame (docs/hardware.md). Contacts between perceived boxes use the perception's tolerance.
  Intrinsics intrinsics;
  double depth_noise = 0.0;  // 1/m, see render.h; 0 renders exact depth
  uint64_t noise_seed = 1;
  PerceptionOptions perception;
  // Partial and perceived knowledge: the unknown space (docs/unknown-space.md) and what it
  // says about the observed boxes.
  UnknownOptions unknown;
  HiddenOptions hidden;
};

/// One box as the sensor knows it. `contacts` holds only contacts with the ground and with other
/// observed boxes, unless ObserveOptions::hidden_contacts_known.
struct ObservedBox {
  Box box;
  int visible_vertices = 8;  // 0 in perceived knowledge: a marker is seen, not vertices
  std::vector<Contact> contacts;
  // What the unknown space implies (false and empty in full knowledge):
  // its seen contacts cannot hold it, so unseen bodies must push at these points (on its faces
  // that border unknown space; empty if even those cannot hold it).
  bool supported_by_hidden = false;
  std::vector<Contact> hidden_supports;
  // an upper or side face borders unknown room for an unseen box resting against it, of at
  // most this mass (kg: the unknown volume beside those faces at the box's density).
  bool may_carry_hidden = false;
  double carried_mass_bound = 0.0;
  std::vector<int> hidden_faces;  // those faces (unknown_space.h numbering)
  // Upper or side faces within HiddenOptions::touch_cells of a surface the sensor saw but did
  // not recognise as a box: a body it did not recognise rests or leans on the box there (or
  // stands that close to it). Stronger than room: something is there.
  std::vector<int> touched_faces;
  // Perceived knowledge: how far (m) the box's true surface may lie from its perceived one.
  double pose_uncertainty = 0.0;
};

struct Observation {
  Knowledge knowledge = Knowledge::kFull;
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // m, the first view's camera
  std::vector<Eigen::Vector3d> more_viewpoints;         // the other views fused into it
  double friction = kDefaultFriction;
  std::vector<Plane> walls;  // the fixed environment is known
  std::vector<ObservedBox> boxes;
  std::shared_ptr<const UnknownSpace> unknown;  // none in full knowledge

  const ObservedBox* find(int id) const;
  /// The friction of a contact with body `other` (contacts.h ids): a wall's own when it has one,
  /// else the observation's.
  double friction_with(int other) const;
  /// The observed boxes as a scene (for a selector that simulates what it sees).
  Scene as_scene() const;
};

/// The default camera: from the +x side, 30 deg above the horizon, three bounding radii (at least
/// 2 m) from the centre of the scene's bounding box, looking at that centre.
Eigen::Vector3d default_viewpoint(const Scene& scene);

/// Why a camera cannot be at `eye` (not finite, at or below the ground, inside a box); empty
/// when it can.
std::string invalid_viewpoint_reason(const Scene& scene, const Eigen::Vector3d& eye);

/// Whether the segment from `eye` to `target` crosses the interior of one of `boxes`.
bool sight_blocked(const std::vector<Box>& boxes, const Eigen::Vector3d& eye,
                   const Eigen::Vector3d& target);

/// How many of the box's 8 vertices the camera at `eye` sees: the segment from the eye to the
/// vertex crosses no box's interior (the box's own included).
int visible_vertices(const Scene& scene, size_t box_index, const Eigen::Vector3d& eye);

/// Fails on an invalid viewpoint (not finite, or at or below the ground, or inside a box).
Result<Observation> observe(const Scene& truth, const ObserveOptions& options);

/// The contact-inference step: every observed box's contacts with the ground, the walls and the
/// other observed boxes, from the observed poses alone (what a camera-only robot can know).
/// Bodies closer than `tolerance` touch; bodies farther apart but within the sum of their
/// pose_uncertainty more may touch (`uncertain`).
void infer_contacts(Observation& observation, double tolerance);

/// Several views' perceptions as one: a box seen in several keeps the pose of the view whose
/// marker showed it by the most pixels; `unseen` is what no view saw.
Perception fuse_perceptions(const std::vector<Perception>& perceptions);

/// The hidden-support inference: marks every observed box supported_by_hidden and
/// may_carry_hidden from its contacts and `observation.unknown` (nothing without one).
void infer_hidden(Observation& observation, const HiddenOptions& options);

/// How much removing the box could matter to bodies its sensor has not seen (0 in full
/// knowledge): 2 when a body the sensor saw but did not recognise touches an upper face
/// (`touched_faces`, normal within 60 deg of up: something rests on it); else 1 when it is
/// supported_by_hidden (what holds it may lean on it too) or one of its hidden faces is an upper
/// one (normal within 60 deg of up: room for something unseen to rest on it); else 0.
/// docs/selectors.md measures what it is worth.
int occlusion_risk(const ObservedBox& box);

/// An observation of perceived boxes (perception.h, one per box: fused from several views by
/// fuse_perceptions) in a known environment: their pose uncertainty, their contacts, the unknown
/// space of the frames (OctoMap) and what it implies.
/// RESOURCE_EXHAUSTED, before any map is built, when the unknown space around the perceived boxes
/// would need more than kMaxOccupancyCells (limits.h).
Result<Observation> perceived_observation(const Perception& perception,
                                          const std::vector<View>& views,
                                          const std::vector<Plane>& walls, double friction,
                                          const PerceptionOptions& perception_options,
                                          const UnknownOptions& unknown = {},
                                          const HiddenOptions& hidden = {});

}  // namespace adom
