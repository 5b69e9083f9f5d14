// SPDX-License-Identifier: Apache-2.0
// The "mujoco" engine: MuJoCo 2.2.2 (Debian libmujoco-dev) with its native box-box and
// box-plane contact, soft constraints and, by default, elliptic friction cones with no-slip
// iterations, which hold a box on a slope without creep. The model is written as MJCF and
// loaded from memory. docs/physics.md compares it with the simbody engine.

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "adom/physics.h"
#include "physics/mujoco_box_box_guard.h"

namespace adom {
namespace {

// MuJoCo reports through global hooks: warnings (contact buffer full, bad accelerations) are
// read from mjData's counters instead of letting it print to stdout and MUJOCO_LOG.TXT, and an
// error, which by default ends the process, becomes an exception. The box-box collider is
// guarded against its phantom contacts (physics/mujoco_box_box_guard.h).
void install_hooks() {
  static std::once_flag once;
  std::call_once(once, [] {
    mujoco::guard_box_box_collider();
    mju_user_warning = [](const char* msg) { spdlog::debug("mujoco: {}", msg); };
    mju_user_error = [](const char* msg) {
      throw std::runtime_error(std::string("mujoco: ") + msg);
    };
  });
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

// Contacts are bounded by nconmax and constraint rows by njmax (MuJoCo 2.2 allocates both up
// front, njmax quadratically); a simulation starts small and grows on overflow.
// MuJoCo 2.2 allocates a simulation's whole working memory (its "stack") up front, growing with
// the square of the contact rows: a bound keeps one request from taking the machine's memory.
constexpr double kMaxDataBytes = 1024.0 * (1 << 20);

struct Capacity {
  int contacts;
  int rows() const {
    return 4 * contacts;
  }  // a pyramidal condim-3 contact takes 4 rows, elliptic 3
};

std::string mjcf(const Scene& scene, const ParamValues& c, Capacity cap) {
  std::string x = "<mujoco model=\"adom\"><compiler angle=\"radian\"/>";
  x += "<size nconmax=\"" + std::to_string(cap.contacts) + "\" njmax=\"" +
       std::to_string(cap.rows()) + "\"/>";
  x += "<option timestep=\"" + num(c.at("timestep")) + "\" iterations=\"" +
       num(c.at("iterations")) + "\" tolerance=\"" + num(c.at("tolerance")) +
       "\" noslip_iterations=\"" + num(c.at("noslip_iterations")) + "\" cone=\"" +
       (c.at("cone") == 1.0 ? "elliptic" : "pyramidal") + "\" impratio=\"" + num(c.at("impratio")) +
       "\" gravity=\"0 0 " + num(-kGravity) + "\"><flag energy=\"enable\"/></option>";
  x += "<default><geom condim=\"3\" solref=\"" + num(c.at("timeconst")) +
       " 1\"/></default><worldbody>";
  // Fixed supports win friction mixing (priority), so a wall's own friction is the one used.
  for (const Plane& p : scene.supports())
    x += "<geom type=\"plane\" size=\"0 0 1\" priority=\"1\" pos=\"" + vec(p.offset * p.normal) +
         "\" zaxis=\"" + vec(p.normal) + "\" friction=\"" +
         num(p.friction.value_or(scene.friction)) + " 0 0\"/>";
  // A held box is a body without a joint, which MuJoCo welds to the world.
  for (const Box& b : scene.boxes) {
    const Eigen::Quaterniond q = b.orientation;
    x += "<body pos=\"" + vec(b.position) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " +
         num(q.y()) + " " + num(q.z()) + "\">" + (scene.is_held(b.id) ? "" : "<freejoint/>") +
         "<geom type=\"box\" size=\"" + vec(b.half_size()) + "\" density=\"" + num(b.density) +
         "\" friction=\"" + num(scene.friction) + " 0 0\"/></body>";
  }
  return x + "</worldbody></mujoco>";
}

Result<mjModel*> load(const std::string& xml) {
  // The XML parser and model compiler are not documented as thread-safe; DBA starts
  // simulations from several threads.
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of fixed arrays: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "adom.xml", static_cast<int>(xml.size())) != 0)
    return Error{"mujoco: could not make the in-memory model file"};
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "adom.xml")], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML("adom.xml", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!model) return Error{std::string("mujoco could not load the scene: ") + error};
  return model;
}

class MujocoSimulation final : public Simulation {
 public:
  MujocoSimulation(Scene scene, ParamValues config)
      : scene_(std::move(scene)), config_(std::move(config)) {
    int joint = 0;
    for (const Box& b : scene_.boxes) joint_.push_back(scene_.is_held(b.id) ? -1 : joint++);
  }
  ~MujocoSimulation() override { release(); }

  // Builds the model for `wanted` contacts or, where that passes the memory bound, for the most
  // that fit, down to `at_least`: the buffer is a guess that trades memory for speed, and an
  // overflow grows it and redoes the interval (no outcome changes).
  Result<bool> build_within(Capacity wanted, int at_least) {
    auto built = build(wanted);
    for (Capacity cap = wanted; !built && too_large_ && cap.contacts > at_least;) {
      cap.contacts = std::max(at_least, static_cast<int>(0.85 * cap.contacts));
      built = build(cap);
    }
    return built;
  }

  // Builds the model for `cap`; fails with a sentence if MuJoCo refuses the scene or its data
  // would take more than kMaxDataBytes (then too_large_ says so).
  Result<bool> build(Capacity cap) {
    too_large_ = false;
    // The compiler itself allocates a trial mjData: refuse what is far too large before it tries
    // (about 40 bytes per squared row, measured on 2.2.2), then check the exact size.
    const double rows = cap.rows();
    if (40.0 * rows * rows > 1.25 * kMaxDataBytes) return too_large(40.0 * rows * rows, cap);
    auto model = load(mjcf(scene_, config_, cap));
    if (!model) return Error{model.error()};
    if (const double bytes = static_cast<double>((*model)->nstack) * sizeof(mjtNum);
        bytes > kMaxDataBytes) {
      mj_deleteModel(*model);
      return too_large(bytes, cap);
    }
    std::vector<double> qpos, qvel;
    double t = 0.0;
    if (data_) {
      qpos.assign(data_->qpos, data_->qpos + model_->nq);
      qvel.assign(data_->qvel, data_->qvel + model_->nv);
      t = data_->time;
    }
    release();
    model_ = *model;
    try {
      data_ = mj_makeData(model_);
    } catch (const std::runtime_error&) {  // the error hook's: MuJoCo could not allocate
      data_ = nullptr;
    }
    if (!data_)
      return Error{"mujoco could not allocate its data for " + std::to_string(cap.contacts) +
                       " contacts: lower contacts_per_box",
                   ErrorCode::kInvalidArgument};
    if (!qpos.empty()) {
      std::copy(qpos.begin(), qpos.end(), data_->qpos);
      std::copy(qvel.begin(), qvel.end(), data_->qvel);
    }
    data_->time = t;
    cap_ = cap;
    return true;
  }

  void advance(double dt) override {
    if (!(dt > 0.0)) return;
    const double end = data_->time + dt;
    const double h = model_->opt.timestep;
    // A step that overflowed the contact buffers dropped contacts: grow them and redo the
    // interval from where it started.
    const std::vector<double> qpos(data_->qpos, data_->qpos + model_->nq),
        qvel(data_->qvel, data_->qvel + model_->nv);
    const double start = data_->time;
    for (;;) {
      // At least one step: an interval under half a step would otherwise never advance, and a
      // loop that waits for the time to pass would never end.
      do {
        mj_step(model_, data_);
        ++steps_;
        if (poll_stop()) return;
      } while (data_->time < end - 0.5 * h);
      if (data_->warning[mjWARN_BADQACC].number || data_->warning[mjWARN_BADQPOS].number ||
          data_->warning[mjWARN_BADQVEL].number)
        throw SimulationDiverged(
            "mujoco: the simulation diverged (bad accelerations); try a smaller timestep");
      if (!data_->warning[mjWARN_CONTACTFULL].number && !data_->warning[mjWARN_CNSTRFULL].number)
        return;
      std::copy(qpos.begin(), qpos.end(), data_->qpos);
      std::copy(qvel.begin(), qvel.end(), data_->qvel);
      data_->time = start;
      if (auto grown = build_within({2 * cap_.contacts}, cap_.contacts + 1); !grown)
        throw std::runtime_error(grown.error());
    }
  }

  double time() const override { return data_->time; }

  Error too_large(double bytes, Capacity cap) {
    too_large_ = true;
    return Error{"mujoco would need about " + std::to_string(static_cast<long>(bytes / (1 << 20))) +
                     " MiB for " + std::to_string(cap.contacts) + " contacts of " +
                     std::to_string(scene_.boxes.size()) +
                     " boxes (at most 1024 MiB): lower contacts_per_box, or use fewer boxes",
                 ErrorCode::kInvalidArgument};
  }

  Scene scene() const override {
    Scene out = scene_;
    for (size_t i = 0; i < out.boxes.size(); ++i) {
      if (joint_[i] < 0) continue;  // held: where the scene has it
      const double* q = data_->qpos + 7 * joint_[i];
      out.boxes[i].position = Eigen::Vector3d(q[0], q[1], q[2]);
      out.boxes[i].orientation = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
    }
    return out;
  }

  // Free joints: qvel holds the linear velocity (world) then the angular one (body frame).
  double max_speed() const override { return fastest(0); }
  double max_spin() const override { return fastest(3); }
  // mj_step leaves positions' derived quantities one step behind (and none before the first
  // step): recompute them for the current state. The trajectory does not change: the solver's
  // warm start is written only by a step.
  double energy() const override {
    mj_fwdPosition(model_, data_);
    mj_energyPos(model_, data_);
    mj_energyVel(model_, data_);
    return data_->energy[0] + data_->energy[1];
  }
  long work() const override { return steps_; }

 private:
  double fastest(int offset) const {
    double m = 0.0;
    for (int j : joint_)
      if (j >= 0)
        m = std::max(m, Eigen::Map<const Eigen::Vector3d>(data_->qvel + 6 * j + offset).norm());
    return m;
  }
  void release() {
    if (data_) mj_deleteData(data_);
    if (model_) mj_deleteModel(model_);
    data_ = nullptr;
    model_ = nullptr;
  }

  Scene scene_;
  ParamValues config_;
  std::vector<int> joint_;  // each box's free joint (its 7 qpos, 6 qvel), -1 when held
  Capacity cap_{0};
  bool too_large_ = false;  // the last build was refused for its memory
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  long steps_ = 0;
};

}  // namespace

void register_mujoco(EngineRegistry& registry) {
  (void)registry.add(
      {"mujoco",
       "MuJoCo 2.2.2: native box contact, soft constraints, elliptic friction cones with no-slip "
       "iterations (docs/physics.md)",
       {{"timestep", "s", 2e-3, 1e-5, 1e-2},
        {"timeconst",
         "contact solref time constant, s (stiffer when smaller; MuJoCo uses at least 2 timesteps)",
         0.005, 1e-4, 1.0},
        {"cone", "0: pyramidal friction cone (creeps on slopes), 1: elliptic", 1, 0, 1,
         ParamType::kBoolean},
        {"noslip_iterations", "no-slip solver iterations after the main solver (0: off)", 20, 0,
         1000, ParamType::kInteger},
        {"iterations", "main constraint solver iterations", 100, 1, 10000, ParamType::kInteger},
        {"tolerance", "main solver tolerance", 1e-8, 0.0, 1e-2},
        {"impratio", "frictional-to-normal constraint impedance ratio (elliptic cones)", 1.0, 1.0,
         100.0},
        {"contacts_per_box",
         "initial contact buffer per box (plus 32); grown on overflow and the interval redone, "
         "so it trades memory for speed and changes no outcome",
         12, 0, 1000, ParamType::kInteger}},
       [](const Scene& scene, const ParamValues& config) -> Result<std::unique_ptr<Simulation>> {
         if (config.at("cone") != 0.0 && config.at("cone") != 1.0)
           return Error{"mujoco's cone is 0 (pyramidal) or 1 (elliptic)"};
         install_hooks();
         auto sim = std::make_unique<MujocoSimulation>(scene, config);
         const int boxes = static_cast<int>(scene.boxes.size());
         const int per_box = static_cast<int>(config.at("contacts_per_box"));
         if (auto built = sim->build_within({per_box * boxes + 32}, 32); !built)
           return Error{built.error()};
         return std::unique_ptr<Simulation>(std::move(sim));
       }});
}

}  // namespace adom
