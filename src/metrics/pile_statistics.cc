// SPDX-License-Identifier: Apache-2.0
#include "adom/pile_statistics.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "adom/contacts.h"
#include "adom/input_check.h"
#include "adom/scene_io.h"

namespace adom {

PileStatistics pile_statistics(const Scene& scene) {
  PileStatistics s;
  s.boxes = static_cast<double>(scene.boxes.size());
  if (scene.boxes.empty()) return s;
  const double lean_cos = std::cos(kLeanDegrees * std::numbers::pi / 180.0);
  int touched = 0, on_several = 0, leaning = 0;
  const std::vector<BoxContacts> contacts = find_contacts(scene);
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& b = scene.boxes[i];
    for (const Eigen::Vector3d& c : b.corners()) s.height = std::max(s.height, c.z());
    // The box axis nearest the vertical: the largest |z| among the rotation's columns.
    const Eigen::Matrix3d r = b.orientation.toRotationMatrix();
    if (r.row(2).cwiseAbs().maxCoeff() < lean_cos) ++leaning;
    std::set<int> bodies, supports;
    for (const Contact& c : contacts[i].contacts) {
      bodies.insert(c.other);
      if (c.other > 0 && c.normal.z() < -kSupportNormalZ) supports.insert(c.other);
    }
    touched += static_cast<int>(bodies.size());
    on_several += supports.size() >= 2;
  }
  const double n = s.boxes;
  s.contacts_per_box = touched / n;
  s.on_several_boxes = on_several / n;
  s.leaning = leaning / n;
  s.unbalanced = check_input(scene).balanced ? 0.0 : 1.0;
  return s;
}

PileSetStatistics pile_set_statistics(std::string name, const std::vector<Scene>& piles) {
  PileSetStatistics out;
  out.name = std::move(name);
  out.piles = static_cast<int>(piles.size());
  if (piles.empty()) return out;
  std::vector<PileStatistics> each;
  for (const Scene& p : piles) each.push_back(pile_statistics(p));
  // Each statistic as a member pointer, so that mean and spread are computed one way for all.
  const double n = static_cast<double>(each.size());
  for (auto field :
       {&PileStatistics::boxes, &PileStatistics::height, &PileStatistics::contacts_per_box,
        &PileStatistics::on_several_boxes, &PileStatistics::leaning, &PileStatistics::unbalanced}) {
    double sum = 0.0, ss = 0.0;
    for (const PileStatistics& e : each) sum += e.*field;
    const double mean = sum / n;
    for (const PileStatistics& e : each) ss += (e.*field - mean) * (e.*field - mean);
    out.mean.*field = mean;
    out.standard_error.*field = each.size() < 2 ? 0.0 : std::sqrt(ss / (n - 1) / n);
  }
  return out;
}

Result<std::vector<Scene>> load_pile_folder(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return Error{folder + " is not a folder of scene files"};
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  if (ec) return Error{"cannot list " + folder + ": " + ec.message()};
  if (files.empty()) return Error{folder + " holds no *.json scene files"};
  std::sort(files.begin(), files.end());
  std::vector<Scene> piles;
  for (const fs::path& f : files) {
    auto scene = load_scene(f.string());
    if (!scene) return Error{scene.error()};
    piles.push_back(std::move(scene).value());
  }
  return piles;
}

}  // namespace adom
