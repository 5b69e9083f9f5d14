// SPDX-License-Identifier: Apache-2.0
// glTF export: the file's layout by hand (GLB header), then the model read back: one node per
// box named by its id, whose cube's vertices land on the box's own corners once the y-up root is
// undone, with faces wound outwards.

#include "adom/io/gltf.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>

#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

uint32_t u32(const std::string& bytes, size_t at) {
  uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

tinygltf::Model read_back(const std::string& bytes, io::GltfLayout layout) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok =
      layout == io::GltfLayout::kBinary
          ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                        reinterpret_cast<const unsigned char*>(bytes.data()),
                                        static_cast<unsigned>(bytes.size()))
          : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                       static_cast<unsigned>(bytes.size()), "");
  EXPECT_TRUE(ok) << err;
  EXPECT_TRUE(warn.empty()) << warn;
  return model;
}

Eigen::Affine3d transform_of(const tinygltf::Node& n) {
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) t.translate(Eigen::Vector3d(n.translation.data()));
  if (n.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale.data()));
  return t;
}

template <class T>
const T* accessor_data(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[accessor];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  return reinterpret_cast<const T*>(m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset);
}

Scene two_turned_boxes() {
  Scene s;
  s.boxes.push_back(testing::aligned_box(4, {0.4, 0.2, 0.1}, 0.0, 0.0, 0.0));
  Box b = testing::aligned_box(9, {0.3, 0.3, 0.6}, 1.0, -0.5, 0.0);
  b.orientation = testing::about_y(testing::deg(20)) *
                  Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  b.position.z() = 0.5;
  s.boxes.push_back(b);
  return s;
}

TEST(Gltf, BinaryFileHasTheGlbHeaderAndItsOwnLength) {
  const auto bytes = io::scene_to_gltf(two_turned_boxes());
  ASSERT_TRUE(bytes) << bytes.error();
  ASSERT_GE(bytes->size(), 20u);
  EXPECT_EQ(bytes->substr(0, 4), "glTF");
  EXPECT_EQ(u32(*bytes, 4), 2u);             // container version
  EXPECT_EQ(u32(*bytes, 8), bytes->size());  // total length
  EXPECT_EQ(u32(*bytes, 16), 0x4E4F534Au);   // first chunk: "JSON"
  EXPECT_EQ(u32(*bytes, 12) % 4, 0u);        // chunks are 4-byte aligned
}

TEST(Gltf, EveryBoxIsANodeNamedByItsIdWhoseCubeLandsOnTheBoxCorners) {
  const Scene scene = two_turned_boxes();
  for (const auto layout : {io::GltfLayout::kBinary, io::GltfLayout::kText}) {
    const tinygltf::Model m = read_back(*io::scene_to_gltf(scene, layout), layout);
    ASSERT_EQ(m.scenes.size(), 1u);
    ASSERT_EQ(m.scenes[0].nodes.size(), 1u);
    const tinygltf::Node& root = m.nodes[m.scenes[0].nodes[0]];
    ASSERT_EQ(root.children.size(), scene.boxes.size() + 1);  // the ground, then the boxes
    // The root turns z up into y up: adom's +z is glTF's +y, adom's +y is glTF's -z.
    const Eigen::Affine3d to_y_up = transform_of(root);
    EXPECT_LT((to_y_up.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(),
              1e-12);
    EXPECT_LT((to_y_up.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(),
              1e-12);

    for (size_t i = 0; i < scene.boxes.size(); ++i) {
      const Box& box = scene.boxes[i];
      const tinygltf::Node& node = m.nodes[root.children[i + 1]];
      EXPECT_EQ(node.name, std::to_string(box.id));
      EXPECT_EQ(node.extras.Get("id").Get<int>(), box.id);
      const tinygltf::Primitive& prim = m.meshes[node.mesh].primitives[0];
      const tinygltf::Accessor& pos = m.accessors[prim.attributes.at("POSITION")];
      const float* p = accessor_data<float>(m, prim.attributes.at("POSITION"));
      const float* n = accessor_data<float>(m, prim.attributes.at("NORMAL"));
      const uint16_t* tri = accessor_data<uint16_t>(m, prim.indices);
      ASSERT_EQ(pos.count, 24u);
      ASSERT_EQ(m.accessors[prim.indices].count, 36u);
      // Back in adom's z-up world: every vertex is one of the box's 8 corners.
      const Eigen::Affine3d to_world = transform_of(node);
      const auto corners = box.corners();
      for (size_t v = 0; v < pos.count; ++v) {
        const Eigen::Vector3d w = to_world * Eigen::Vector3f(p + 3 * v).cast<double>();
        double nearest = 1e9;
        for (const auto& c : corners) nearest = std::min(nearest, (w - c).norm());
        EXPECT_LT(nearest, 1e-6) << "box " << box.id << " vertex " << v;
      }
      // Each triangle winds counter-clockwise seen from outside, along its vertex normal.
      for (int t = 0; t < 12; ++t) {
        Eigen::Vector3d q[3];
        for (int k = 0; k < 3; ++k) q[k] = Eigen::Vector3f(p + 3 * tri[3 * t + k]).cast<double>();
        const Eigen::Vector3d face = (q[1] - q[0]).cross(q[2] - q[0]);
        EXPECT_GT(face.dot(Eigen::Vector3f(n + 3 * tri[3 * t]).cast<double>()), 0.0)
            << "triangle " << t;
        EXPECT_GT(face.dot(q[0] + q[1] + q[2]), 0.0) << "triangle " << t << " faces inwards";
      }
    }
    // The ground's top is the plane z = 0.
    const tinygltf::Node& ground = m.nodes[root.children[0]];
    EXPECT_EQ(ground.name, "ground");
    EXPECT_NEAR((transform_of(ground) * Eigen::Vector3d(0, 0, 0.5)).z(), 0.0, 1e-12);
  }
}

TEST(Gltf, AnEmptySceneIsJustTheGround) {
  const auto bytes = io::scene_to_gltf(Scene{});
  ASSERT_TRUE(bytes);
  const tinygltf::Model m = read_back(*bytes, io::GltfLayout::kBinary);
  EXPECT_EQ(m.nodes.size(), 2u);
}

TEST(Gltf, FileNamesSayTheLayoutAndOthersAreRefused) {
  const auto dir = testing::scratch();
  const Scene scene = two_turned_boxes();
  ASSERT_TRUE(io::write_gltf((dir / "pile.glb").string(), scene));
  ASSERT_TRUE(io::write_gltf((dir / "pile.gltf").string(), scene));
  EXPECT_EQ(read_text_file((dir / "pile.glb").string())->substr(0, 4), "glTF");
  EXPECT_EQ(read_text_file((dir / "pile.gltf").string())->front(), '{');
  const auto wrong = io::write_gltf((dir / "pile.obj").string(), scene);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().find("*.glb"), std::string::npos) << wrong.error();
  EXPECT_FALSE(io::write_gltf("/nonexistent-dir/pile.glb", scene));
}

TEST(Gltf, AdomExportWritesTheSameBytesAndRefusesOtherFormats) {
  const auto dir = testing::scratch();
  const auto scene_path = (dir / "export-scene.json").string();
  ASSERT_TRUE(write_text_file(scene_path, scene_to_json(two_turned_boxes())));
  const auto out = (dir / "export.glb").string();
  const auto run = testing::adom("export --scene " + scene_path + " --out " + out);
  ASSERT_EQ(run.code, 0) << run.err;
  // The file's scene went through JSON: compare with the export of the scene as read back.
  EXPECT_EQ(*read_text_file(out), *io::scene_to_gltf(*load_scene(scene_path)));
  const auto bad = testing::adom("export --scene " + scene_path + " --format obj --out " + out);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("gltf"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace adom
