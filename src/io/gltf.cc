// SPDX-License-Identifier: Apache-2.0
#include "adom/io/gltf.h"

#include <tiny_gltf.h>

#include <fstream>
#include <sstream>

#include "adom/render.h"

namespace adom::io {
namespace {

constexpr double kGroundMargin = 0.5;  // m of ground beyond the pile on every side

// A unit cube centred on the origin: four vertices per face so that each face has its own
// normal (flat shading), two triangles per face, counter-clockwise seen from outside.
struct CubeMesh {
  std::vector<float> positions, normals;
  std::vector<uint16_t> indices;
};

CubeMesh unit_cube() {
  CubeMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {1, -1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // u x v = +axis
      const auto base = static_cast<uint16_t>(m.positions.size() / 3);
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        float p[3], n[3] = {0, 0, 0};
        p[axis] = 0.5f * sign;
        p[u] = 0.5f * a;
        p[v] = 0.5f * b * sign;  // mirrored on the negative face so it still winds outwards
        n[axis] = static_cast<float>(sign);
        m.positions.insert(m.positions.end(), p, p + 3);
        m.normals.insert(m.normals.end(), n, n + 3);
      }
      for (int k : {0, 1, 2, 0, 2, 3}) m.indices.push_back(static_cast<uint16_t>(base + k));
    }
  return m;
}

// Appends `bytes` to the model's one buffer (4-byte aligned) and returns its view.
int add_view(tinygltf::Model& model, const void* bytes, size_t size, int target) {
  std::vector<unsigned char>& data = model.buffers[0].data;
  while (data.size() % 4) data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  view.target = target;
  data.insert(data.end(), static_cast<const unsigned char*>(bytes),
              static_cast<const unsigned char*>(bytes) + size);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& model, int view, int component, size_t count, int type,
                 std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.count = count;
  a.type = type;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size() - 1);
}

int add_material(tinygltf::Model& model, const std::string& name, const Rgb& colour) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {colour[0] / 255.0, colour[1] / 255.0, colour[2] / 255.0,
                                            1.0};
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = 0.9;
  model.materials.push_back(m);
  return static_cast<int>(model.materials.size() - 1);
}

// One mesh per material: glTF binds materials to primitives, not nodes.
int add_cube_mesh(tinygltf::Model& model, int position, int normal, int index, int material) {
  tinygltf::Primitive prim;
  prim.attributes = {{"POSITION", position}, {"NORMAL", normal}};
  prim.indices = index;
  prim.material = material;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);
  return static_cast<int>(model.meshes.size() - 1);
}

tinygltf::Model model_of(const Scene& scene) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "adom";
  model.buffers.resize(1);
  const CubeMesh cube = unit_cube();
  const size_t vertices = cube.positions.size() / 3;
  const int position =
      add_accessor(model,
                   add_view(model, cube.positions.data(), cube.positions.size() * 4,
                            TINYGLTF_TARGET_ARRAY_BUFFER),
                   TINYGLTF_COMPONENT_TYPE_FLOAT, vertices, TINYGLTF_TYPE_VEC3, {-0.5, -0.5, -0.5},
                   {0.5, 0.5, 0.5});
  const int normal = add_accessor(
      model,
      add_view(model, cube.normals.data(), cube.normals.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
      TINYGLTF_COMPONENT_TYPE_FLOAT, vertices, TINYGLTF_TYPE_VEC3);
  const int index = add_accessor(model,
                                 add_view(model, cube.indices.data(), cube.indices.size() * 2,
                                          TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, cube.indices.size(),
                                 TINYGLTF_TYPE_SCALAR);

  // glTF is y-up: a quarter turn about x takes adom's z-up world to it (z -> y, y -> -z).
  tinygltf::Node root;
  root.name = "adom world (z up)";
  root.rotation = {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};  // x, y, z, w
  model.nodes.push_back(root);

  const Eigen::AlignedBox3d bounds =
      scene.boxes.empty() ? Eigen::AlignedBox3d(Eigen::Vector3d::Zero()) : scene.bounds();
  tinygltf::Node ground;
  ground.name = "ground";
  ground.mesh = add_cube_mesh(model, position, normal, index,
                              add_material(model, "ground", Rgb{200, 200, 200}));
  const Eigen::Vector2d centre = 0.5 * (bounds.min() + bounds.max()).head<2>();
  const Eigen::Vector2d extent =
      (bounds.max() - bounds.min()).head<2>().array() + 2 * kGroundMargin;
  ground.translation = {centre.x(), centre.y(), -0.005};  // a 1 cm slab whose top is z = 0
  ground.scale = {extent.x(), extent.y(), 0.01};
  model.nodes.push_back(ground);
  model.nodes[0].children.push_back(1);

  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& b = scene.boxes[i];
    tinygltf::Node node;
    node.name = std::to_string(b.id);
    node.mesh = add_cube_mesh(
        model, position, normal, index,
        add_material(model, "box " + node.name, illustration_colour(static_cast<int>(i))));
    const Eigen::Quaterniond q = b.orientation.normalized();
    node.translation = {b.position.x(), b.position.y(), b.position.z()};
    node.rotation = {q.x(), q.y(), q.z(), q.w()};
    node.scale = {b.size.x(), b.size.y(), b.size.z()};
    node.extras = tinygltf::Value(tinygltf::Value::Object{{"id", tinygltf::Value(b.id)}});
    model.nodes.push_back(node);
    model.nodes[0].children.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  tinygltf::Scene s;
  s.name = "pile";
  s.nodes = {0};
  model.scenes.push_back(s);
  model.defaultScene = 0;
  return model;
}

}  // namespace

Result<std::string> scene_to_gltf(const Scene& scene, GltfLayout layout) {
  const tinygltf::Model model = model_of(scene);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  const bool binary = layout == GltfLayout::kBinary;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, binary))
    return Error{"could not write the glTF model"};
  return out.str();
}

Result<bool> write_gltf(const std::string& path, const Scene& scene) {
  const auto ends_with = [&](const std::string& suffix) {
    return path.size() >= suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (!ends_with(".glb") && !ends_with(".gltf"))
    return Error{"a glTF file is named *.glb (binary) or *.gltf (text): " + path};
  auto bytes = scene_to_gltf(scene, ends_with(".glb") ? GltfLayout::kBinary : GltfLayout::kText);
  if (!bytes) return Error{bytes.error()};
  std::ofstream out(path, std::ios::binary);
  if (!out || !out.write(bytes->data(), static_cast<std::streamsize>(bytes->size())) ||
      !out.flush())
    return Error{"cannot write " + path};
  return true;
}

}  // namespace adom::io
