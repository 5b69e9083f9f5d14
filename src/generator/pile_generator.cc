// SPDX-License-Identifier: Apache-2.0
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "adom/generator.h"
#include "adom/limits.h"
#include "adom/random.h"
#include "geometry/box_collision.h"

namespace adom {
namespace {

constexpr double kClearance = 2e-3;  // m between dropped boxes
constexpr double kLiftStep = 0.02;   // m, height search resolution when stacking the drop

// Cube root by Newton's method: libm's cbrt is not guaranteed identical across machines.
double cube_root(double v) {
  double x = 1.0;
  for (int i = 0; i < 60; ++i) x = (2.0 * x + v / (x * x)) / 3.0;
  return x;
}

// A factor log-symmetric in [1/s, s] from division only.
double stretch(Rng& rng, double s) {
  const double f = rng.uniform(1.0, s);
  return rng.uniform() < 0.5 ? f : 1.0 / f;
}

Eigen::Vector3d sample_size(Rng& rng, const PileSpec& spec) {
  const double v = rng.uniform(spec.min_volume, spec.max_volume);
  const double e = cube_root(v);
  const double a = stretch(rng, spec.max_stretch);
  const double b = stretch(rng, spec.max_stretch);
  return {e * a, e * b, v / (e * a * e * b)};
}

bool clashes(const Box& box, const std::vector<Box>& placed) {
  geometry::PairContact pc;
  const geometry::BoxGeom g = geometry::geom_of(box);
  return std::any_of(placed.begin(), placed.end(), [&](const Box& other) {
    return geometry::box_box_contact(g, geometry::geom_of(other), pc, kClearance);
  });
}

}  // namespace

std::string PileSpec::invalid_reason() const {
  const std::string most = std::to_string(kMaxBoxes);
  if (objects < 0 || objects > kMaxBoxes)
    return "objects must be in [0, " + most + "] (0: random; at most " + most +
           " boxes a pile, docs/limits.md)";
  if (objects == 0 && (min_objects < 1 || max_objects < min_objects || max_objects > kMaxBoxes))
    return "object count range must satisfy 1 <= min <= max <= " + most + " (docs/limits.md)";
  if (!(min_volume > 0.0) || !(max_volume >= min_volume) || max_volume > 1000.0)
    return "volumes must satisfy 0 < min <= max <= 1000 m^3";
  if (!(max_stretch >= 1.0) || max_stretch > 10.0) return "max_stretch must be in [1, 10]";
  if (!(density > 0.0) || density > 1e5) return "density must be in (0, 1e5] kg/m^3";
  if (!(friction >= 0.0) || friction > 10.0) return "friction must be in [0, 10]";
  if (!(layers >= 0.5) || layers > 100.0) return "layers must be in [0.5, 100]";
  return {};
}

Scene drop_boxes(const PileSpec& spec) {
  Rng rng(spec.seed);
  const int n = spec.objects > 0
                    ? spec.objects
                    : static_cast<int>(rng.uniform_int(spec.min_objects, spec.max_objects));
  std::vector<Eigen::Vector3d> sizes;
  double footprint = 0.0, longest = 0.0;
  for (int i = 0; i < n; ++i) {
    sizes.push_back(sample_size(rng, spec));
    const double e = cube_root(sizes.back().prod());
    footprint += e * e;
    longest = std::max(longest, sizes.back().norm());
  }
  // Wide enough for the pile to spread over ~`layers` layers and for any box at any attitude.
  const double side = std::max(std::sqrt(footprint / spec.layers), longest * 1.5);
  const double half = 0.5 * side;

  Scene scene;
  scene.seed = spec.seed;
  scene.friction = spec.friction;
  for (const Eigen::Vector3d& normal : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                        Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)})
    scene.walls.push_back(Plane{normal, -half, {}});  // solid beyond |x| or |y| = half

  for (int i = 0; i < n; ++i) {
    Box b;
    b.id = i + 1;
    b.size = sizes[i];
    b.density = spec.density;
    b.orientation = rng.rotation();
    const Eigen::Vector3d extent = b.rotation().cwiseAbs() * b.half_size();
    b.position = {rng.uniform(-half + extent.x(), half - extent.x()),
                  rng.uniform(-half + extent.y(), half - extent.y()), extent.z() + kClearance};
    while (clashes(b, scene.boxes)) b.position.z() += kLiftStep;
    scene.boxes.push_back(b);
  }
  return scene;
}

std::string default_drop_engine(const std::string& engine) {
  return engine == "simbody" ? "mujoco" : engine;
}

std::string CertifyPolicy::invalid_reason() const {
  if (max_resettles < 0 || max_redraws < 0) return "resettles and redraws must be >= 0";
  if (!(other_drift > 0.0 && other_drift <= 1.0)) return "other_drift must be in (0, 1] m";
  if (!(other_creep >= 0.0 && other_creep <= 1.0))
    return "the creep bound must be in [0, 1] m/s (0: none)";
  if (!drop_engine.empty() && !engine_registry().find(drop_engine))
    return "unknown drop engine '" + drop_engine + "' (adom engines lists them)";
  for (const std::string& e : other_engines.value_or(std::vector<std::string>{})) {
    if (e == "none") return "'none' (no other engine certifies) cannot be named with other engines";
    if (e == "all") return "'all' (every engine certifies) cannot be named with other engines";
    if (!engine_registry().find(e))
      return "unknown engine '" + e + "' to certify with (adom engines lists them)";
  }
  return "";
}

std::string CertifyPolicy::drop_engine_for(const std::string& engine) const {
  return drop_engine.empty() ? default_drop_engine(engine) : drop_engine;
}

std::vector<std::string> CertifyPolicy::other_engines_for(const std::string& engine) const {
  if (other_engines) return *other_engines;
  return default_certify_engines(engine, drop_engine_for(engine));
}

std::vector<std::string> default_certify_engines(const std::string& engine,
                                                 const std::string& drop_engine) {
  // Backwards through the registry (simbody, the default, is first): the engines added for speed
  // certify first, so a draw one of them rejects costs no simbody certificate.
  std::vector<std::string> others;
  const auto& engines = engine_registry().list();
  for (auto it = engines.rbegin(); it != engines.rend(); ++it)
    if (it->name != engine && it->name != drop_engine) others.push_back(it->name);
  return others;
}

std::optional<std::vector<std::string>> certify_engines_named(
    const std::vector<std::string>& named) {
  if (named.empty()) return std::nullopt;
  if (named.size() == 1 && named.front() == "none") return std::vector<std::string>{};
  // "all" in the default's order, cheapest first; a pile's own engine is skipped where it
  // certifies.
  if (named.size() == 1 && named.front() == "all") return default_certify_engines("", "");
  return named;
}

namespace {

// Sinking into another contact model is over in a fraction of a second; what still moves in a
// certificate's second half creeps on (ode pile 19 of seed 2013: 0.9 mm/s in mujoco, 12 mm once
// at rest).
// Fails a certificate that passed but whose last half moved a box faster than the creep bound;
// true when it did.
bool fail_if_creeping(RestCertificate& cert, const CertifyPolicy& policy) {
  if (!cert.at_rest || policy.other_creep <= 0.0 ||
      cert.second_half.distance <= policy.other_creep * cert.time / 2)
    return false;
  cert.at_rest = false;
  return true;
}

// A settle that holds the test a creeping certificate failed: no box moving faster than the
// creep bound over half a certificate. The default criterion's 0.2 mm in 0.2 s passes a creep of
// up to 1 mm/s at once, so a resettle with it would end where the last one did.
PhysicsParams creep_settle(PhysicsParams params, const CertifyPolicy& policy) {
  RestCriteria& r = params.rest;
  r.rest_hold = std::max(r.rest_hold, r.certify_time / 2);
  r.rest_drift = std::min(r.rest_drift, policy.other_creep * r.rest_hold);
  return params;
}

}  // namespace

RestCertificate certify_in_other_engine(const Scene& pile, const std::string& engine,
                                        const RestCriteria& rest, const CertifyPolicy& policy,
                                        const SettleMonitor& monitor, const StopCondition& stop) {
  PhysicsParams checker{engine, rest, {}};
  checker.rest.certify_drift = policy.other_drift;
  RestCertificate cert = certify_rest(pile, checker, monitor, stop);
  fail_if_creeping(cert, policy);
  return cert;
}

namespace {

// The engines that certify a pile after its own: the policy's, and the drop engine of a hand-off
// (the pile passed through it), each once.
std::vector<std::string> other_certifiers(const CertifyPolicy& policy, const std::string& own,
                                          const std::string& drop) {
  std::vector<std::string> engines;
  for (const std::string& e : policy.other_engines_for(own))
    if (e != own && std::find(engines.begin(), engines.end(), e) == engines.end())
      engines.push_back(e);
  if (drop != own && std::find(engines.begin(), engines.end(), drop) == engines.end())
    engines.push_back(drop);
  return engines;
}

// An engine that cannot model the pile (its memory, its limits) is the caller's to fix, not a
// failure of the generation: said before anything is simulated.
std::string cannot_model(const Scene& dropped, const PhysicsParams& params, const char* role) {
  auto sim = start_simulation(dropped, params);
  if (sim) return "";
  return std::string(role) + " engine '" + params.engine +
         "' cannot model this pile: " + sim.error();
}

}  // namespace

std::string generation_left(const std::string& phase, const PhysicsParams& params,
                            const CertifyPolicy& policy) {
  const std::string drop = policy.drop_engine_for(params.engine);
  std::vector<std::pair<std::string, std::string>> plan{{"drop", drop}, {"settle", drop}};
  if (drop != params.engine) plan.emplace_back("handoff", params.engine);
  plan.emplace_back("certify", params.engine);
  for (const std::string& e : other_certifiers(policy, params.engine, drop))
    plan.emplace_back("certify:" + e, e);
  const auto find = [&](const std::string& name) {
    return std::find_if(plan.begin(), plan.end(), [&](const auto& p) { return p.first == name; });
  };
  // A resettle is followed by the certificate again.
  auto next = phase == "resettle" ? find("certify") : find(phase);
  if (phase != "resettle" && next != plan.end()) ++next;
  std::string left;
  for (auto it = next; it != plan.end(); ++it) {
    const bool certificate = it->first.rfind("certify", 0) == 0;
    char bound[48];
    std::snprintf(bound, sizeof bound, certificate ? " (%g s)" : " (<= %g s simulated)",
                  certificate ? params.rest.certify_time : params.rest.max_time);
    left += (left.empty() ? "then " : ", ") + it->second + " " +
            (certificate ? std::string("certify") : it->first) + bound;
  }
  return left;
}

std::string describe_phases(const std::vector<PhysicsPhase>& phases) {
  std::string text;
  double wall = 0.0;
  for (const PhysicsPhase& p : phases) {
    char line[160];
    std::snprintf(line, sizeof line, "%s%s%s %.2f s simulated in %.2f s", text.empty() ? "" : ", ",
                  p.engine.empty() ? "" : (p.engine + " ").c_str(), p.name.c_str(), p.time,
                  p.seconds);
    text += line;
    wall += p.seconds;
  }
  char total[64];
  std::snprintf(total, sizeof total, " (%.2f s in all)", wall);
  return text + total;
}

Result<GeneratedPile> generate_pile(const PileSpec& spec, const PhysicsParams& params,
                                    const CertifyPolicy& policy, const SettleMonitor& monitor,
                                    const StopCondition& stop, const PhaseStarted& started) {
  if (auto e = spec.invalid_reason(); !e.empty()) return Error{e};
  if (auto e = params.invalid_reason(); !e.empty()) return Error{e};
  if (auto e = policy.invalid_reason(); !e.empty()) return Error{e};
  GeneratedPile g;
  g.drop_engine = policy.drop_engine_for(params.engine);
  const bool handoff = g.drop_engine != params.engine;
  // The drop engine runs with its own defaults: the pile's parameters are its engine's.
  const PhysicsParams dropper = handoff ? PhysicsParams{g.drop_engine, params.rest, {}} : params;
  {
    // Without a hand-off the drop engine is the pile's: one start tells for both.
    const Scene dropped = drop_boxes(spec);
    if (auto e = cannot_model(dropped, dropper, "the drop"); !e.empty()) return Error{e};
    if (handoff)
      if (auto e = cannot_model(dropped, params, "the pile's"); !e.empty()) return Error{e};
  }
  bool stopped = false;
  const SettleMonitor watch = [&](const Simulation& sim) {
    return !(stopped = stopped || (monitor && !monitor(sim)));
  };
  const auto begin = [&](const std::string& name, const std::string& engine) {
    if (started) started(name, engine);
  };
  // A settle the engine stopped returns at once; `stopped` then says why the pile is unfinished.
  const auto settled = [&](const std::string& name, const Scene& scene, const PhysicsParams& p) {
    begin(name, p.engine);
    SettleOutcome out = settle(scene, p, watch, stop);
    stopped = stopped || out.stopped;
    g.phases.push_back(phase(name, out));
    g.phases.back().engine = p.engine;
    return out;
  };
  const auto certified = [&](const std::string& name, const std::string& engine, auto certify) {
    begin(name, engine);
    RestCertificate c = certify();
    g.phases.push_back(phase(name, c));
    g.phases.back().engine = engine;
    return c;
  };
  const std::vector<std::string> others = other_certifiers(policy, params.engine, g.drop_engine);
  const Error stopped_error{"the generation was stopped", ErrorCode::kUnavailable};
  std::pair<std::string, RestCertificate> last_failure;  // the engine and its certificate
  for (g.redraws = 0; g.redraws <= policy.max_redraws; ++g.redraws) {
    PileSpec draw = spec;
    if (g.redraws > 0) draw.seed = derive_seed(spec.seed, static_cast<uint64_t>(g.redraws));
    const SettleOutcome boxed = settled("drop", drop_boxes(draw), dropper);
    if (stopped) return stopped_error;
    Scene freed = boxed.scene;
    freed.walls.clear();
    SettleOutcome standing = settled("settle", freed, dropper);
    g.settle_time = boxed.time + standing.time;
    g.handoff_drift = {};
    if (handoff && !stopped) {
      const Scene dropped = standing.scene;
      standing = settled("handoff", dropped, params);
      g.settle_time += standing.time;
      g.handoff_drift = max_drift(dropped, standing.scene);
    }
    for (g.resettles = 0;; ++g.resettles) {
      if (stopped) return stopped_error;
      g.certificate = certified("certify", params.engine,
                                [&] { return certify_rest(standing.scene, params, watch, stop); });
      if (stopped || g.certificate.stopped) return stopped_error;
      // A hand-off's poses are another contact model's rest, held to the creep bound as the other
      // engines' certificates are (hand-off pile 264 of seed 2013: simbody swings mujoco's box 18
      // by 0.9 mm about once a second). The pile's engine settles on rather than it being redrawn.
      const bool crept = handoff && fail_if_creeping(g.certificate, policy);
      if (crept)
        spdlog::info(
            "seed {}: draw {} still moves in {} after the hand-off (box {} moved "
            "{:.2f} mm in the last {:.2f} s): settling on",
            spec.seed, g.redraws, params.engine, g.certificate.second_half.id,
            g.certificate.second_half.distance * 1e3, g.certificate.time / 2);
      g.rest = standing.rest && g.certificate.at_rest;
      if (g.rest || g.resettles == policy.max_resettles) break;
      standing = settled("resettle", standing.scene, crept ? creep_settle(params, policy) : params);
      g.settle_time += standing.time;
    }
    g.pile = standing.scene;
    g.pile.seed = spec.seed;
    // Resettling would not help here: the pile is at rest in params' engine, so it would not
    // move there, and the other engine's verdict would stay the same.
    last_failure = {params.engine, g.certificate};
    for (const std::string& engine : others) {
      if (!g.rest) break;
      const RestCertificate other = certified("certify:" + engine, engine, [&] {
        return certify_in_other_engine(g.pile, engine, params.rest, policy, watch, stop);
      });
      if (stopped || other.stopped) return stopped_error;
      if (!other.at_rest) {
        g.rest = false;
        ++g.engine_rejections;
        last_failure = {engine, other};
        // Within the fall bound, it was still moving at the end: say how much, since that is why.
        const bool fell = other.drift.distance > policy.other_drift;
        const Drift& why = fell ? other.drift : other.second_half;
        spdlog::info("seed {}: draw {} is at rest in {} but not in {} (box {} moved {:.2f} mm{})",
                     spec.seed, g.redraws, params.engine, engine, why.id, why.distance * 1e3,
                     fell ? "" : fmt::format(" in the last {:.2f} s", other.time / 2));
      }
    }
    if (g.rest) return g;
  }
  const auto& [engine, failed] = last_failure;
  return Error{"no pile drawn from seed " + std::to_string(spec.seed) +
               " came to certified rest in " + std::to_string(policy.max_redraws + 1) +
               " draws (last: box " + std::to_string(failed.drift.id) + " moved " +
               std::to_string(failed.drift.distance * 1e3) + " mm when re-settled in " + engine +
               ")"};
}

}  // namespace adom
