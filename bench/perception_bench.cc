// SPDX-License-Identifier: Apache-2.0
// Perception figures (issue 11): pose errors of perceived boxes on generated piles with depth
// noise off and on, how often a selector's choice on the perceived observation equals its choice
// with full and with partial knowledge, and the frame-to-selection latency on a 25-box pile
// (grab = render, segment + pose, contacts, KBA).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "adom/generator.h"
#include "adom/observation.h"
#include "adom/perception.h"
#include "adom/render.h"
#include "adom/selector_registry.h"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Errors {
  std::vector<double> position_mm, orientation_deg;
  int seen = 0, boxes = 0;
};

void print(const char* label, const Errors& e) {
  std::printf(
      "%-12s seen %4d / %4d boxes (%.0f%%)  position mm p50 %6.2f p90 %7.2f  orientation deg p50 "
      "%6.2f p90 %6.2f\n",
      label, e.seen, e.boxes, 100.0 * e.seen / std::max(1, e.boxes), quantile(e.position_mm, 0.5),
      quantile(e.position_mm, 0.9), quantile(e.orientation_deg, 0.5),
      quantile(e.orientation_deg, 0.9));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom perception figures"};
  int piles = 20, first_seed = 4001, latency_runs = 20;
  std::string engine = "mujoco";
  app.add_option("--piles", piles)->capture_default_str();
  app.add_option("--first-seed", first_seed)->capture_default_str();
  app.add_option("--engine", engine, "engine that generates the piles (and DBA's rollouts)")
      ->capture_default_str();
  app.add_option("--latency-runs", latency_runs)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  adom::PhysicsParams physics;
  physics.engine = engine;

  Errors exact, noisy;
  const std::vector<std::string> selectors{"cha", "kba", "dba"};
  std::vector<int> same_full(selectors.size()), same_partial(selectors.size());
  int compared = 0;
  for (int k = 0; k < piles; ++k) {
    adom::PileSpec spec;
    spec.seed = static_cast<uint64_t>(first_seed + k);
    const auto pile = adom::generate_pile(spec, physics);
    if (!pile) continue;
    const adom::Scene& s = pile->pile;
    const auto cam = *adom::scene_camera(s, std::nullopt);
    const auto table = *adom::marker_table_for(s, cam.position());
    for (double noise : {0.0, adom::kKinectDepthNoise}) {
      adom::RenderOptions r;
      r.depth_noise = noise;
      r.noise_seed = spec.seed;
      const auto p = *adom::perceive(adom::render_frame(s, cam, &table, r), cam, table);
      Errors& e = noise > 0 ? noisy : exact;
      e.boxes += static_cast<int>(s.boxes.size());
      e.seen += static_cast<int>(p.boxes.size());
      for (const adom::PerceivedBox& b : p.boxes) {
        const adom::Box& t = *s.find(b.box.id);
        e.position_mm.push_back(1e3 * (b.box.position - t.position).norm());
        e.orientation_deg.push_back(adom::box_orientation_error(t, b.box.orientation));
      }
    }
    adom::ObserveOptions full, partial, perceived;
    partial.knowledge = adom::Knowledge::kPartial;
    perceived.knowledge = adom::Knowledge::kPerceived;
    perceived.depth_noise = adom::kKinectDepthNoise;
    const auto of = *adom::observe(s, full), op = *adom::observe(s, partial),
               oc = *adom::observe(s, perceived);
    ++compared;
    for (size_t i = 0; i < selectors.size(); ++i) {
      const auto sel = adom::default_registry().create(selectors[i], {}, {physics}).value();
      const auto c = sel->rank(oc, {}).selected;
      same_full[i] += c == sel->rank(of, {}).selected;
      same_partial[i] += c == sel->rank(op, {}).selected;
    }
  }
  std::printf("pose errors over %d generated piles (seeds %d-%d, %s), Kinect noise k = %.3g/m:\n",
              piles, first_seed, first_seed + piles - 1, engine.c_str(), adom::kKinectDepthNoise);
  print("noise off", exact);
  print("noise on", noisy);
  std::printf("perceived (noise on) selection equals the one with:\n");
  for (size_t i = 0; i < selectors.size(); ++i)
    std::printf("  %-4s full knowledge %2d / %d piles, partial knowledge %2d / %d\n",
                selectors[i].c_str(), same_full[i], compared, same_partial[i], compared);

  adom::PileSpec big;
  big.seed = static_cast<uint64_t>(first_seed);
  big.objects = 25;
  const adom::Scene s = adom::generate_pile(big, physics)->pile;
  const auto cam = *adom::scene_camera(s, std::nullopt);
  const auto table = *adom::marker_table_for(s, cam.position());
  const auto kba = adom::default_registry().create("kba").value();
  std::vector<double> grab, perceive, contacts, select, total;
  for (int run = 0; run < latency_runs; ++run) {
    adom::RenderOptions r;
    r.depth_noise = adom::kKinectDepthNoise;
    r.noise_seed = static_cast<uint64_t>(run + 1);
    auto t0 = Clock::now();
    const adom::Frame f = adom::render_frame(s, cam, &table, r);
    grab.push_back(ms_since(t0));
    auto t1 = Clock::now();
    const auto p = *adom::perceive(f, cam, table);
    perceive.push_back(ms_since(t1));
    auto t2 = Clock::now();
    const adom::Observation obs =
        adom::perceived_observation(p, {{&f, cam}}, s.walls, s.friction, {}).value();
    contacts.push_back(ms_since(t2));
    auto t3 = Clock::now();
    (void)kba->rank(obs, {});
    select.push_back(ms_since(t3));
    total.push_back(ms_since(t0));
  }
  std::printf(
      "latency, 640x480 frame of a 25-box pile (seed %d), median of %d runs, ms: grab (render) "
      "%.1f, segment + pose %.1f, contacts + unknown space + hidden inference %.1f, KBA %.1f, "
      "frame to selection %.1f (without grab "
      "%.1f)\n",
      first_seed, latency_runs, quantile(grab, 0.5), quantile(perceive, 0.5),
      quantile(contacts, 0.5), quantile(select, 0.5), quantile(total, 0.5),
      quantile(total, 0.5) - quantile(grab, 0.5));
  return 0;
}
