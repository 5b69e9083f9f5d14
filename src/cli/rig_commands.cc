// SPDX-License-Identifier: Apache-2.0
#include "cli/rig_commands.h"

#include <filesystem>
#include <functional>
#include <iostream>

#include "adom/io/gltf.h"
#include "adom/io/png.h"
#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/kinect.h"
#include "adom/observation.h"
#include "adom/perception.h"
#include "adom/picture.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"
#include "adom/v1/rig.pb.h"
#include "cli/bad_input.h"
#include "cli/input_warning.h"
#include "cli/physics_options.h"

namespace adom::cli {
namespace {

void write_rgb(const std::string& path, const Frame& frame, std::vector<uint8_t> rgb) {
  need(io::write_png(path, io::Image<uint8_t>{frame.width, frame.height, 3, std::move(rgb)}));
}

// "box 7, lifted along (0.00, 0.00, 1.00)".
std::string described(int box, const std::optional<Eigen::Vector3d>& direction) {
  std::string text = "box " + std::to_string(box);
  if (direction) {
    const Eigen::Vector3d d = direction->normalized();
    char buf[64];
    std::snprintf(buf, sizeof buf, ", lifted along (%.2f, %.2f, %.2f)", d.x(), d.y(), d.z());
    text += buf;
  }
  return text;
}

int render(const RigCommands& c, const Scene& scene) {
  Intrinsics k;
  if (c.width < 64 || c.width > 4096) throw BadInput{"--width must be 64-4096 pixels"};
  const double zoom = c.width / 640.0;
  k = {c.width,      c.width * 3 / 4,     525.0 * zoom,
       525.0 * zoom, (c.width - 1) / 2.0, (c.width * 3 / 4 - 1) / 2.0};
  const CameraModel camera =
      framing(need(scene_camera(scene, vector_option(c.viewpoint, "--viewpoint"), k)), scene);
  std::optional<int> highlight = c.highlight;
  std::optional<Eigen::Vector3d> direction = vector_option(c.direction, "--direction");
  if (highlight && !scene.find(*highlight))
    throw BadInput{"--highlight: the scene has no box " + std::to_string(*highlight)};
  if (direction && !highlight)
    throw BadInput{"--direction needs --highlight (the box it starts from)"};
  if (direction && (!direction->allFinite() || direction->norm() < 1e-9))
    throw BadInput{"--direction must be a non-zero vector"};
  // A selector's pick is highlighted with its direction, and the caption says whose it is.
  std::string said = highlight ? described(*highlight, direction) : "";
  if (!c.selector.empty()) {
    if (highlight) throw BadInput{"--selector chooses the highlighted box: drop --highlight"};
    const auto selector = need(default_registry().create(c.selector, {}));
    ObserveOptions observing;
    observing.knowledge = need(knowledge_from_string(c.knowledge));
    const Selection s = selector->rank(need(observe(scene, observing)), {});
    highlight = s.selected, direction = s.direction;
    said = c.selector + ", " + c.knowledge +
           " knowledge: " + (highlight ? described(*highlight, direction) : "no safe box");
  }
  const std::string caption = c.caption.empty() ? said : c.caption;
  std::optional<PictureArrow> arrow;
  if (highlight && direction) arrow = PictureArrow{*highlight, direction->normalized()};
  RenderOptions options;
  options.illustration = true;
  options.highlight = highlight;
  const Frame frame = render_frame(scene, camera, nullptr, options);
  std::vector<uint8_t> picture =
      annotated_picture(frame, render_ids(scene, camera), camera, scene, arrow, caption);
  if (!c.unknown.empty()) {
    // What a camera at the default viewpoint has not seen, drawn over this picture.
    ObserveOptions observing;
    observing.knowledge = need(knowledge_from_string(c.unknown));
    if (observing.knowledge == Knowledge::kFull)
      throw BadInput{"--unknown: full knowledge has no unknown space (partial or perceived)"};
    const Observation seen = need(observe(scene, observing));
    if (seen.unknown)
      draw_unknown(picture, camera, seen.unknown->cells(), seen.unknown->resolution());
  }
  write_rgb(c.out, frame, std::move(picture));
  return 0;
}

int export_model(const RigCommands& c, const Scene& scene) {
  if (c.format != "gltf") throw BadInput{"--format: the one 3-D format is gltf"};
  need(io::write_gltf(c.out, scene));
  return 0;
}

// The frames `adom record` and `adom perceive` read: the simulated rig over --scene (frame k with
// its own noise draw), a recording (--recording) or a camera driver (--camera).
struct FrameSource {
  CameraModel camera;
  std::optional<DimensionTable> table;  // the boxes' markers, when known
  std::function<Result<Frame>(int)> grab;
  std::unique_ptr<Camera> device;
};

FrameSource frame_source(const RigCommands& c, const Scene* scene) {
  if (c.noise != 0 && c.noise != 1) throw BadInput{"--noise is 0 (exact depth) or 1 (Kinect-like)"};
  const int sources = (scene != nullptr) + !c.recording.empty() + !c.camera.name.empty();
  if (sources != 1)
    throw BadInput{
        "say where the frames come from: --scene (the simulated rig), --recording or "
        "--camera (one of them)"};
  FrameSource source;
  if (scene) {
    source.camera = need(scene_camera(*scene, vector_option(c.viewpoint, "--viewpoint")));
    source.table = need(marker_table_for(*scene, source.camera.position()));
    source.grab = [&c, scene, camera = source.camera, table = *source.table](int k) {
      RenderOptions render;
      render.depth_noise = c.noise ? kKinectDepthNoise : 0.0;
      render.noise_seed = c.noise_seed + static_cast<uint64_t>(k);
      Frame frame = render_frame(*scene, camera, &table, render);
      frame.timestamp = k / 30.0;
      return Result<Frame>(std::move(frame));
    };
    return source;
  }
  if (!c.viewpoint.empty())
    throw BadInput{"--viewpoint places the simulated rig's camera (--scene)"};
  source.device =
      c.camera.name.empty() ? need(open_recorded_camera(c.recording)) : open_camera(c.camera);
  source.camera = source.device->model();
  std::string markers = c.markers;
  if (markers.empty() && !c.recording.empty() &&
      std::filesystem::exists(std::filesystem::path(c.recording) / "markers.json"))
    markers = (std::filesystem::path(c.recording) / "markers.json").string();
  if (!markers.empty()) source.table = need(io::load_dimension_table(markers));
  source.grab = [device = source.device.get()](int) { return device->grab(); };
  return source;
}

// Frames from any source as a recording hardware sessions replay (TUM RGB-D with camera.json)
// or as a fakenect dump (INDEX.txt; camera.json beside it for --calibration), with markers.json
// when the markers are known.
int record(const RigCommands& c, const Scene* scene) {
  namespace fs = std::filesystem;
  if (c.record_format != "tum" && c.record_format != "fakenect")
    throw BadInput{"--format is tum (the recordings sessions replay) or fakenect"};
  const bool fakenect = c.record_format == "fakenect";
  FrameSource source = frame_source(c, scene);
  make_new_folder(c.out, "--out");
  for (int k = 0; k < c.frames; ++k) {
    Result<Frame> frame = source.grab(k);
    if (!frame && frame.code() == ErrorCode::kUnavailable && k > 0) {
      std::cerr << "adom record: " << k << " frames written, the source has no more ("
                << frame.error() << ")\n";
      break;
    }
    if (fakenect)
      need(write_fakenect_frame(c.out, need(std::move(frame)), k));
    else
      need(record_frame(c.out, source.camera, need(std::move(frame))));
  }
  if (fakenect)
    need(write_text_file((fs::path(c.out) / "camera.json").string(),
                         io::to_json(io::to_proto(source.camera))));
  if (source.table)
    need(write_text_file((fs::path(c.out) / "markers.json").string(),
                         io::to_json(io::to_proto(*source.table))));
  return 0;
}

int perceive(const RigCommands& c, const Scene* scene) {
  // With --camera the scene, if given, is the truth the errors are measured against.
  FrameSource source = frame_source(c, c.camera.name.empty() ? scene : nullptr);
  if (!source.table) throw BadInput{"--markers: the camera's boxes need their dimension table"};
  const CameraModel& camera = source.camera;
  const DimensionTable& table = *source.table;
  const Frame frame = need(source.grab(0));
  PerceptionOptions options;
  options.inflate = c.inflate;
  const Perception perception = need(adom::perceive(frame, camera, table, options));

  std::error_code ec;
  std::filesystem::create_directories(c.out, ec);
  if (ec) throw BadInput{"cannot create " + c.out + ": " + ec.message()};
  const std::filesystem::path dir(c.out);
  write_rgb((dir / "colour.png").string(), frame, frame.rgb);
  need(io::write_png(
      (dir / "depth.png").string(),
      io::Image<uint16_t>{frame.width, frame.height, 1, io::depth_to_tum(frame.depth)}));
  write_rgb((dir / "depth_colour.png").string(), frame, depth_picture(frame, &perception.label));
  std::vector<uint8_t> segmented = segmentation_overlay(frame, camera, table, perception);
  const int rows = static_cast<int>(segmented.size() / (3 * static_cast<size_t>(frame.width)));
  need(io::write_png((dir / "segmentation.png").string(),
                     io::Image<uint8_t>{frame.width, rows, 3, std::move(segmented)}));
  need(write_text_file((dir / "camera.json").string(), io::to_json(io::to_proto(camera))));
  need(write_text_file((dir / "markers.json").string(), io::to_json(io::to_proto(table))));

  v1::PerceptionReport report;
  for (const PerceivedBox& b : perception.boxes) {
    v1::PerceivedObject* o = report.add_perceived();
    o->set_id(b.box.id);
    *o->mutable_box() = io::to_proto(b.box);
    o->set_pixels(b.pixels);
    if (const Box* truth = scene ? scene->find(b.box.id) : nullptr) {
      o->set_position_error((b.box.position - truth->position).norm());
      o->set_orientation_error(box_orientation_error(*truth, b.box.orientation));
    }
  }
  for (int id : perception.unseen) report.add_unseen(id);
  std::cout << io::to_json(report) << "\n";
  return 0;
}

}  // namespace

void add_rig_commands(CLI::App& app, RigCommands& c) {
  c.render = app.add_subcommand("render", "draw a pile as a PNG picture (ids, a highlighted box)");
  c.render->add_option("--scene", c.scene, "scene file")->required();
  c.render->add_option("--out", c.out, "PNG file to write")->required();
  c.render->add_option("--highlight", c.highlight,
                       "id of a box to draw striped red and black (no palette box is)");
  c.render->add_option("--selector", c.selector,
                       "highlight this selector's pick with its direction, and say so in the "
                       "caption");
  c.render->add_option("--knowledge", c.knowledge, "--selector's knowledge: full|partial|perceived")
      ->capture_default_str();
  c.render->add_option("--caption", c.caption,
                       "the caption (default: the selector, knowledge, box and direction)");
  c.render
      ->add_option("--direction", c.direction,
                   "x,y,z: an arrow from the highlighted box (KBA's removal direction)")
      ->delimiter(',');
  c.render->add_option("--width", c.width, "picture width in pixels (height 3/4 of it)")
      ->capture_default_str();
  c.render->add_option("--unknown", c.unknown,
                       "partial|perceived: draw, translucent, what a camera at the default "
                       "viewpoint has not seen (docs/unknown-space.md)");

  c.exporter = app.add_subcommand(
      "export", "write a pile as a 3-D model for glTF viewers (each box a node named by its id)");
  c.exporter->add_option("--scene", c.scene, "scene file")->required();
  c.exporter->add_option("--format", c.format, "gltf")->capture_default_str();
  c.exporter->add_option("--out", c.out, "*.glb (binary glTF) or *.gltf (text)")->required();

  c.perceive = app.add_subcommand("perceive",
                                  "a frame of the simulated RGB-D camera (or of a camera driver) "
                                  "and the boxes perceived in it");
  c.perceive->add_option("--scene", c.scene,
                         "scene file: the truth (the simulated rig looks at it unless --camera)");
  c.perceive
      ->add_option("--out", c.out,
                   "folder for colour.png, depth.png (16-bit, 5000/m), depth_colour.png (for "
                   "people), segmentation.png, "
                   "camera.json and markers.json")
      ->required();
  c.record = app.add_subcommand(
      "record",
      "frames of the simulated rig (--scene), a recording or a camera driver, written as a TUM "
      "RGB-D recording hardware sessions replay or as a fakenect dump, with markers.json");
  c.record->add_option("--scene", c.scene, "scene file: record the simulated rig looking at it");
  c.record->add_option("--recording", c.recording, "record from a TUM recording's frames");
  c.record
      ->add_option("--format", c.record_format,
                   "tum (rgb/, depth/, associations.txt, camera.json) or fakenect (INDEX.txt and "
                   "PGM/PPM dumps, camera.json beside them: what libfreenect's fakenect replays)")
      ->capture_default_str();
  c.record->add_option("--out", c.out, "a new folder for the recording")->required();
  c.record->add_option("--frames", c.frames, "frames, 1/30 s apart, each its own noise draw")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  for (CLI::App* a : {c.perceive, c.record}) {
    a->add_option("--camera", c.camera.name, "frames from this camera driver (kinect)");
    a->add_option("--camera-param", c.camera.params, "a driver setting, key=value (repeat)");
    a->add_option("--calibration", c.camera.calibration,
                  "camera.json (adom.v1.CameraInfo): the driver's intrinsics and pose");
    a->add_option("--markers", c.markers,
                  "markers.json: the dimension table of a camera's or recording's boxes");
    a->add_option("--noise", c.noise, "depth noise: 0 exact, 1 Kinect-like (1.425e-3 z^2)")
        ->capture_default_str();
    a->add_option("--noise-seed", c.noise_seed, "seed of the depth noise")
        ->capture_default_str()
        ->check(kSeedCheck);
  }
  c.perceive->add_option("--inflate", c.inflate, "perceived sizes times this factor, in [1, 2]")
      ->capture_default_str();
  for (CLI::App* a : {c.render, c.perceive, c.record})
    a->add_option("--viewpoint", c.viewpoint, "camera position x,y,z (m); default_viewpoint")
        ->delimiter(',');
}

int run_rig_command(const RigCommands& c) {
  if (!c.perceive->parsed() && !c.record->parsed())
    check_writable(c.out, "--out");  // perceive's and record's --out are folders
  // render writes PNG bytes only: a name that says otherwise would be a file that lies.
  if (c.render->parsed() && !std::filesystem::path(c.out).extension().empty() &&
      std::filesystem::path(c.out).extension() != ".png")
    throw BadInput{"--out " + c.out + ": render writes PNG; name the file *.png"};
  std::optional<Scene> scene;
  if (!c.scene.empty()) {
    scene = need(load_scene(c.scene));
    (void)accept_input(check_input(*scene), c.strict);  // a picture of it is still a picture
  }
  if (c.render->parsed()) return render(c, *scene);
  if (c.exporter->parsed()) return export_model(c, *scene);
  if (c.record->parsed()) return record(c, scene ? &*scene : nullptr);
  return perceive(c, scene ? &*scene : nullptr);
}

}  // namespace adom::cli
