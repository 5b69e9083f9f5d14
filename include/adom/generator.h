// SPDX-License-Identifier: Apache-2.0
#pragma once
// The paper's random piles (Section IV-A): 5-25 concrete boxes of 0.01-0.09 m^3 dropped into a
// bounded region, settled, then left standing on their own. docs/generator.md has the details.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adom/physics.h"
#include "adom/result.h"
#include "adom/scene.h"

namespace adom {

struct PileSpec {
  uint64_t seed = 1;
  int objects = 0;  // 0: uniform in [min_objects, max_objects]
  int min_objects = 5, max_objects = 25;
  double min_volume = 0.01;  // m^3
  double max_volume = 0.09;  // m^3
  double max_stretch =
      1.41421356237309515;  // each of two edges is V^(1/3) times a factor in [1/s, s]
  double density = 2300.0;  // kg/m^3, concrete
  double friction = kDefaultFriction;
  double layers = 1.0;  // the drop region's floor holds about total footprint / layers

  std::string invalid_reason() const;
};

/// The boxes placed at random poses inside the drop region, none overlapping, with the region's
/// four walls; not yet settled.
Scene drop_boxes(const PileSpec& spec);

struct GeneratedPile {
  Scene pile;                   // settled without walls; its seed is the spec's
  bool rest = false;            // settled and certified at rest (certify_rest)
  double settle_time = 0.0;     // simulated s, all settles of the pile kept
  int resettles = 0;            // settles after the first that certification asked for
  int redraws = 0;              // piles drawn and rejected before this one
  RestCertificate certificate;  // the check that passed (or the last that failed)
  int engine_rejections = 0;    // draws certified by params' engine that another engine rejected
  std::vector<PhysicsPhase> phases;  // every simulation run, redrawn piles' too, in order
  std::string drop_engine;           // the engine that dropped the boxes (params' own: no hand-off)
  /// The largest move of any box while the pile's engine settled the drop engine's pile (m,
  /// the last draw; 0 without a hand-off).
  Drift handoff_drift;
};

/// The engine that drops a pile of `engine` unless told otherwise: mujoco for simbody (a drop is
/// seconds of bouncing nobody studies, and Simbody's price for it is ten times MuJoCo's), the
/// engine itself for the others. docs/generator.md, "Hand-off".
std::string default_drop_engine(const std::string& engine);

/// m/s: CertifyPolicy::other_creep unless told otherwise.
inline constexpr double kDefaultCertifyCreep = 3e-4;

/// How a pile is made and how hard generate_pile tries before it gives up.
struct CertifyPolicy {
  int max_resettles = 3;  // settles after a failed certificate, per draw
  int max_redraws = 5;    // further draws, box set k from derive_seed(seed, k)
  /// Engines that must certify the pile too, each started fresh from it with its own default
  /// parameters and the same rest criteria but other_drift (docs/physics.md, "Certified by every
  /// engine"). A draw one of them rejects is redrawn: it stands in one engine, falls in another.
  /// Unset: default_certify_engines (every other engine); empty: none.
  std::optional<std::vector<std::string>> other_engines;
  /// m: the certify_drift of the other engines. Another contact model sinks a pile by fractions
  /// of a millimetre and tilts a tall stack by 1-2 mm; a fall is centimetres.
  double other_drift = 0.01;
  /// m/s: the other engines' certificates also fail a pile with a box moving faster than this
  /// over their last half. A pile near another contact model's friction limit can creep there
  /// at about 1 mm/s, within other_drift after 1 s but more than 1 cm over the next seconds.
  /// The pile's own certificate of a hand-off is held to it too (the poses are the drop
  /// engine's), and a pile that creeps there is settled on until it does not.
  /// 0: no such bound (the piles generated before 2026-12-25).
  double other_creep = kDefaultCertifyCreep;
  /// The engine that drops the boxes and settles them inside and without the walls, with its
  /// own default parameters and the pile's rest criteria; "" is default_drop_engine. When it is
  /// not the pile's engine, that engine settles the pile on from the dropped poses (the hand-off),
  /// certifies it, and the drop engine must certify the result too.
  std::string drop_engine;

  /// Why this policy cannot be used (an unknown engine), or "".
  std::string invalid_reason() const;
  /// drop_engine, or the default for a pile of `engine`.
  std::string drop_engine_for(const std::string& engine) const;
  /// other_engines, or the default for a pile of `engine`.
  std::vector<std::string> other_engines_for(const std::string& engine) const;
};

/// The engines that certify a pile of `engine` dropped in `drop_engine` unless told otherwise:
/// every other registered engine (a hand-off's drop engine certifies it already), cheapest
/// first, so that every pile stands in every contact model. docs/physics.md, "Certified by every
/// engine".
std::vector<std::string> default_certify_engines(const std::string& engine,
                                                 const std::string& drop_engine);

/// The engines to certify with as a user names them (`--certify-engines`, GeneratorSpec):
/// nothing named is the default (unset), the one word "none" is none, the one word "all" every
/// registered engine (the pile's own certifies anyway).
std::optional<std::vector<std::string>> certify_engines_named(
    const std::vector<std::string>& named);

/// `engine`'s certificate (its default parameters, `rest` with certify_drift = policy.other_drift
/// and, over the certificate's last half, a drift bound of policy.other_creep) of a pile another
/// engine made.
RestCertificate certify_in_other_engine(const Scene& pile, const std::string& engine,
                                        const RestCriteria& rest, const CertifyPolicy& policy,
                                        const SettleMonitor& monitor = {},
                                        const StopCondition& stop = {});

/// A generation's simulated time so far, for its monitor: generate_pile settles several times,
/// and each simulation starts its own clock at 0.
class GenerationClock {
 public:
  double operator()(const Simulation& sim) {
    if (sim.time() < previous_) finished_ += previous_;  // a new settle began
    previous_ = sim.time();
    return finished_ + previous_;
  }

 private:
  double finished_ = 0.0, previous_ = 0.0;
};

/// Told as each simulation of a generation begins: its phase (drop, settle, handoff, certify,
/// resettle, certify:ENGINE) and the engine running it. For progress lines.
using PhaseStarted = std::function<void(const std::string& phase, const std::string& engine)>;

/// For progress lines: what a generation of `params`' pile still has to do once `phase` began
/// (e.g. "then simbody handoff (<= 20 s simulated), simbody certify (1 s)"); "" after the last.
/// Resettles and redraws are not foreseen.
std::string generation_left(const std::string& phase, const PhysicsParams& params,
                            const CertifyPolicy& policy);

/// For logs: each phase's engine, name, simulated and wall time, e.g. "mujoco drop 2.1 s
/// simulated in 0.9 s, ...", and the wall time in all.
std::string describe_phases(const std::vector<PhysicsPhase>& phases);

/// Drops and settles inside the walls, removes them and settles again (in the policy's drop
/// engine), hands the pile to params' engine to settle on when that is another; then certifies
/// the pile at rest with a fresh simulation, settling again while that fails, and redrawing the
/// pile (from seeds derived from spec.seed, so still reproducible) when it keeps failing. Fails
/// when no draw came to certified rest (in every engine of the policy), with kInvalidArgument
/// when an engine cannot model the pile, and with kUnavailable as soon as `monitor` returns false
/// or `stop` fires (a deadline, a cancelled call; polled inside the engines).
Result<GeneratedPile> generate_pile(const PileSpec& spec, const PhysicsParams& params,
                                    const CertifyPolicy& policy = {},
                                    const SettleMonitor& monitor = {},
                                    const StopCondition& stop = {},
                                    const PhaseStarted& started = {});

}  // namespace adom
