// Tests of the scene reader (benchmarks/harness/scene.hpp) and of the beam
// builders add_straight_beam / add_arc_beam (beams/model.hpp): every committed
// scene file parses, the paper scenes give the model of docs/scenes.md §1, and each kind
// of bad input is rejected with the right key.
#include "benchmarks/harness/scene.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace bc {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kScenesDir =
    std::filesystem::path(BEAMCONTACT_SOURCE_DIR) / "benchmarks" / "scenes";

constexpr double kPi = std::numbers::pi;

int node_of(const Scene& scene, const std::string& monitor) {
  for (const Monitor& m : scene.model.monitors) {
    if (m.name == monitor) return m.node;
  }
  ADD_FAILURE() << "no monitor " << monitor;
  return 0;
}

int beam_of(const Model& model, const std::string& name) {
  for (std::size_t i = 0; i < model.beams.size(); ++i) {
    if (model.beams[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no beam " << name;
  return 0;
}

const PrescribedMotion* motion_of(const LoadStep& step, int node) {
  for (const PrescribedMotion& motion : step.motions) {
    if (motion.node == node) return &motion;
  }
  return nullptr;
}

std::array<bool, 6> dof_mask(std::initializer_list<int> dofs) {
  std::array<bool, 6> mask{};
  for (const int k : dofs) mask[static_cast<std::size_t>(k)] = true;
  return mask;
}

// ---------------------------------------------------------------------------
// Beam builders

Model model_with_section_and_material() {
  Model model;
  model.materials.push_back(Material{"m", 1e9, 0.3});
  model.sections.push_back(NamedSection{"s", SuperellipseSection(0.1, 0.05, 2.0)});
  return model;
}

void expect_proper_frame(const Mat3& frame) {
  EXPECT_NEAR((frame.transpose() * frame - Mat3::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(frame.determinant(), 1.0, 1e-14);
}

TEST(StraightBeam, QuadraticNodesElementsAndFrame) {
  Model model = model_with_section_and_material();
  const Vec3 start(1.0, 2.0, 3.0), end(1.0, 5.0, 7.0);  // length 5, axis (0, 0.6, 0.8)
  // b_axis not orthogonal to the axis: it is projected.
  const Vec3 b_axis(1.0, 0.6, 0.8);
  const int beam =
      add_straight_beam(model, "B", start, end, 3, ElementType::quadratic, 0, 0, b_axis);
  ASSERT_EQ(beam, 0);
  ASSERT_EQ(model.nodes.size(), 7u);
  ASSERT_EQ(model.elements.size(), 3u);
  const Beam& b = model.beams[0];
  EXPECT_EQ(b.name, "B");
  ASSERT_EQ(b.nodes.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    const Node& node = model.nodes[b.nodes[k]];
    EXPECT_EQ(node.beam, 0);
    EXPECT_NEAR((node.reference_position - (start + (k / 6.0) * (end - start))).norm(), 0.0, 1e-14);
    expect_proper_frame(node.reference_rotation);
    EXPECT_NEAR((node.reference_rotation.col(2) - Vec3(0.0, 0.6, 0.8)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((node.reference_rotation.col(1) - Vec3(1.0, 0.0, 0.0)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((node.reference_rotation.col(0) - Vec3(0.0, -0.8, 0.6)).norm(), 0.0, 1e-14);
  }
  for (int e = 0; e < 3; ++e) {
    const Element& element = model.elements[b.elements[e]];
    EXPECT_EQ(element.type, ElementType::quadratic);
    EXPECT_EQ(element.beam, 0);
    EXPECT_EQ(element.index_in_beam, e);
    EXPECT_EQ(element.nodes[0], b.nodes[2 * e]);
    EXPECT_EQ(element.nodes[1], b.nodes[2 * e + 2]);
    EXPECT_EQ(element.nodes[2], b.nodes[2 * e + 1]);
  }
}

TEST(StraightBeam, LinearElementsAndSecondBeamNumbering) {
  Model model = model_with_section_and_material();
  add_straight_beam(model, "first", Vec3::Zero(), Vec3::UnitX(), 2, ElementType::quadratic, 0, 0,
                    Vec3::UnitZ());
  const int beam = add_straight_beam(model, "second", Vec3::Zero(), Vec3(0.0, 0.0, 2.0), 4,
                                     ElementType::linear, 0, 0, Vec3::UnitY());
  ASSERT_EQ(beam, 1);
  ASSERT_EQ(model.nodes.size(), 5u + 5u);
  const Beam& b = model.beams[1];
  ASSERT_EQ(b.nodes.size(), 5u);
  EXPECT_EQ(b.nodes.front(), 5);
  for (int e = 0; e < 4; ++e) {
    const Element& element = model.elements[b.elements[e]];
    EXPECT_EQ(element.type, ElementType::linear);
    EXPECT_EQ(element.nodes[0], b.nodes[e]);
    EXPECT_EQ(element.nodes[1], b.nodes[e + 1]);
  }
  EXPECT_NEAR(model.nodes[b.nodes[3]].reference_position.z(), 1.5, 1e-15);
  // Along z with b along y: e1 = y × z = x.
  EXPECT_NEAR((model.nodes[b.nodes[0]].reference_rotation.col(0) - Vec3::UnitX()).norm(), 0.0,
              1e-15);
}

TEST(StraightBeam, RejectsDegenerateInput) {
  Model model = model_with_section_and_material();
  const Vec3 a = Vec3::Zero(), b = Vec3::UnitX();
  EXPECT_THROW(add_straight_beam(model, "x", a, a, 2, ElementType::quadratic, 0, 0, Vec3::UnitZ()),
               std::invalid_argument);
  EXPECT_THROW(add_straight_beam(model, "x", a, b, 0, ElementType::quadratic, 0, 0, Vec3::UnitZ()),
               std::invalid_argument);
  EXPECT_THROW(
      add_straight_beam(model, "x", a, b, 2, ElementType::quadratic, 0, 0, Vec3(-3.0, 0.0, 0.0)),
      std::invalid_argument);
  EXPECT_THROW(add_straight_beam(model, "x", a, b, 2, ElementType::quadratic, 0, 0, Vec3::Zero()),
               std::invalid_argument);
  EXPECT_THROW(add_straight_beam(model, "x", a, b, 2, ElementType::quadratic, 1, 0, Vec3::UnitZ()),
               std::invalid_argument);
  EXPECT_TRUE(model.nodes.empty());
  EXPECT_TRUE(model.beams.empty());
}

TEST(ArcBeam, NodesOnTheCircleAndFramesCarriedByTheArc) {
  Model model = model_with_section_and_material();
  const Vec3 center(1.0, -2.0, 0.5);
  const Vec3 axis = Vec3(1.0, 2.0, 2.0) / 3.0;
  const Vec3 radius_vector = Vec3(2.0, -2.0, 1.0);  // ⟂ axis, |r| = 3
  ASSERT_NEAR(axis.dot(radius_vector), 0.0, 1e-15);
  const double angle = 1.3 * kPi;
  const Vec3 b_axis(0.3, -0.5, 0.9);
  add_arc_beam(model, "arc", center, center + radius_vector, 2.0 * axis, angle, 5,
               ElementType::quadratic, 0, 0, b_axis);
  const Beam& beam = model.beams[0];
  ASSERT_EQ(beam.nodes.size(), 11u);
  const Mat3 start_frame = model.nodes[beam.nodes[0]].reference_rotation;
  for (int k = 0; k < 11; ++k) {
    const Node& node = model.nodes[beam.nodes[k]];
    const double turn_angle = angle * k / 10.0;  // middle nodes at mid-angle
    const Mat3 turn = Eigen::AngleAxisd(turn_angle, axis).toRotationMatrix();
    EXPECT_NEAR((node.reference_position - (center + turn * radius_vector)).norm(), 0.0, 1e-13);
    expect_proper_frame(node.reference_rotation);
    const Vec3 tangent = axis.cross(node.reference_position - center).normalized();
    EXPECT_NEAR((node.reference_rotation.col(2) - tangent).norm(), 0.0, 1e-13);
    EXPECT_NEAR((node.reference_rotation - turn * start_frame).norm(), 0.0, 1e-13);
  }
  // The start frame's e2 is b_axis projected orthogonally to the start tangent.
  const Vec3 t0 = axis.cross(radius_vector).normalized();
  const Vec3 expected_e2 = (b_axis - b_axis.dot(t0) * t0).normalized();
  EXPECT_NEAR((start_frame.col(1) - expected_e2).norm(), 0.0, 1e-14);
}

TEST(ArcBeam, RejectsDegenerateInput) {
  Model model = model_with_section_and_material();
  const Vec3 c = Vec3::Zero(), s = Vec3::UnitX(), z = Vec3::UnitZ();
  EXPECT_THROW(add_arc_beam(model, "a", c, c, z, 1.0, 2, ElementType::quadratic, 0, 0, z),
               std::invalid_argument);
  EXPECT_THROW(
      add_arc_beam(model, "a", c, s, Vec3::Zero(), 1.0, 2, ElementType::quadratic, 0, 0, z),
      std::invalid_argument);
  EXPECT_THROW(add_arc_beam(model, "a", c, s, z, 0.0, 2, ElementType::quadratic, 0, 0, z),
               std::invalid_argument);
  EXPECT_THROW(add_arc_beam(model, "a", c, s, z, 1.0, 0, ElementType::quadratic, 0, 0, z),
               std::invalid_argument);
  // Tangent at the start is +y: b_axis along y is parallel to it.
  EXPECT_THROW(
      add_arc_beam(model, "a", c, s, z, 1.0, 2, ElementType::quadratic, 0, 0, Vec3::UnitY()),
      std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Committed scene files

std::vector<std::filesystem::path> scene_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kScenesDir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SceneFiles, EveryCommittedSceneParses) {
  const std::vector<std::filesystem::path> files = scene_files();
  std::set<std::string> names;
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.string());
    try {
      const Scene scene = read_scene(file);
      EXPECT_FALSE(scene.name.empty());
      EXPECT_EQ(scene.source, file);
      EXPECT_FALSE(scene.model.steps.empty());
      names.insert(std::filesystem::relative(file, kScenesDir).generic_string());
    } catch (const SceneError& error) {
      ADD_FAILURE() << error.what();
    }
  }
  for (const char* expected :
       {"validation/cantilever_tip_load.toml", "validation/cantilever_tip_load_linear.toml",
        "validation/roll_up_circle.toml", "validation/bathe_bolourchi.toml",
        "paper/cantilever_case1.toml", "paper/cantilever_case2.toml", "paper/cantilever_case3.toml",
        "paper/cantilever_case4.toml", "paper/fibres_twisting.toml"}) {
    EXPECT_EQ(names.count(expected), 1u) << expected;
  }
}

TEST(SceneFiles, EveryFileStartsWithACommentBlock) {
  for (const std::filesystem::path& file : scene_files()) {
    std::ifstream stream(file);
    std::string first_line;
    std::getline(stream, first_line);
    EXPECT_EQ(first_line.rfind("# ", 0), 0u) << file;
  }
}

TEST(SceneFiles, ReadmeExampleParses) {
  std::ifstream stream(kScenesDir / "README.md");
  std::stringstream readme;
  readme << stream.rdbuf();
  const std::string text = readme.str();
  const std::size_t begin = text.find("```toml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const Scene scene = parse_scene(text.substr(begin + 8, end - begin - 8), "README.md");
  EXPECT_EQ(scene.name, "example");
  EXPECT_EQ(scene.model.beams.size(), 2u);
  EXPECT_EQ(scene.contact.formulation, "msms");
}

TEST(SceneFiles, CantileverCase1Model) {
  const Scene scene = read_scene(kScenesDir / "paper" / "cantilever_case1.toml");
  const Model& model = scene.model;
  EXPECT_EQ(scene.name, "cantilever_case1");
  ASSERT_EQ(model.beams.size(), 2u);
  EXPECT_EQ(model.nodes.size(), 2u * 31u);
  EXPECT_EQ(model.elements.size(), 30u);
  EXPECT_EQ(model.dof_count(), 6 * 62);
  for (const Beam& beam : model.beams) EXPECT_EQ(beam.nodes.size(), 31u);

  const int a = node_of(scene, "A"), b = node_of(scene, "B"), c = node_of(scene, "C"),
            d = node_of(scene, "D");
  EXPECT_EQ((model.nodes[a].reference_position - Vec3(0.0, 2.5, 0.0)).norm(), 0.0);
  EXPECT_NEAR((model.nodes[c].reference_position - Vec3(3.0, 2.5, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ((model.nodes[b].reference_position - Vec3(2.5, 0.0, 0.3)).norm(), 0.0);
  EXPECT_NEAR((model.nodes[d].reference_position - Vec3(2.5, 3.0, 0.3)).norm(), 0.0, 1e-15);
  EXPECT_EQ(a, model.beams[0].nodes.front());
  EXPECT_EQ(c, model.beams[0].nodes.back());
  EXPECT_EQ(b, model.beams[1].nodes.front());
  EXPECT_EQ(d, model.beams[1].nodes.back());

  // Element length 0.2; b semi-axis (local e2) vertical on every node, a horizontal.
  const Element& first = model.elements[0];
  EXPECT_NEAR((model.nodes[first.nodes[1]].reference_position -
               model.nodes[first.nodes[0]].reference_position)
                  .norm(),
              0.2, 1e-14);
  for (const Node& node : model.nodes) {
    EXPECT_NEAR((node.reference_rotation.col(1) - Vec3::UnitZ()).norm(), 0.0, 1e-15);
    EXPECT_NEAR(node.reference_rotation.col(0).z(), 0.0, 1e-15);
  }
  EXPECT_NEAR((model.nodes[a].reference_rotation.col(2) - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((model.nodes[b].reference_rotation.col(2) - Vec3::UnitY()).norm(), 0.0, 1e-15);
  for (const Element& element : model.elements) {
    EXPECT_EQ(model.section_of(element).a(), 0.2);
    EXPECT_EQ(model.section_of(element).b(), 0.1);
    EXPECT_EQ(model.section_of(element).n(), 2.0);
    EXPECT_EQ(model.material_of(element).youngs_modulus, 2.0e11);
    EXPECT_EQ(model.material_of(element).poisson_ratio, 0.3);
  }

  ASSERT_EQ(model.supports.size(), 2u);
  const std::array<bool, 6> all{true, true, true, true, true, true};
  EXPECT_EQ(model.supports[0].node, a);
  EXPECT_EQ(model.supports[1].node, b);
  for (const Support& support : model.supports) {
    EXPECT_TRUE(support.driven);
    EXPECT_EQ(support.dofs, all);
  }

  ASSERT_EQ(model.steps.size(), 2u);
  EXPECT_EQ(model.steps[0].end_time, 1.0);
  EXPECT_EQ(model.steps[0].substeps, 20);
  EXPECT_EQ(model.steps[1].end_time, 2.0);
  EXPECT_EQ(model.steps[1].substeps, 40);
  ASSERT_EQ(model.steps[0].motions.size(), 1u);
  EXPECT_EQ(model.steps[0].motions[0].node, b);
  EXPECT_EQ(model.steps[0].motions[0].displacement, Vec3(0.0, 0.0, -0.3));
  EXPECT_EQ(model.steps[0].motions[0].dofs, dof_mask({0, 1, 2}));
  const PrescribedMotion* a_slide = motion_of(model.steps[1], a);
  const PrescribedMotion* b_slide = motion_of(model.steps[1], b);
  ASSERT_NE(a_slide, nullptr);
  ASSERT_NE(b_slide, nullptr);
  EXPECT_EQ(a_slide->displacement, Vec3(1.5, 0.0, 0.0));
  EXPECT_EQ(b_slide->displacement, Vec3(0.0, 1.5, 0.0));

  EXPECT_EQ(scene.contact.formulation, "msms");
  EXPECT_EQ(scene.contact.penalty, 1.0e9);
}

TEST(SceneFiles, CantileverCase3Rotations) {
  const Scene scene = read_scene(kScenesDir / "paper" / "cantilever_case3.toml");
  const Model& model = scene.model;
  EXPECT_EQ(model.sections[0].section.n(), 2.5);
  const LoadStep& twist = model.steps.at(1);
  EXPECT_TRUE(twist.adaptive);
  EXPECT_EQ(twist.substeps, 200);
  const PrescribedMotion* a = motion_of(twist, node_of(scene, "A"));
  const PrescribedMotion* b = motion_of(twist, node_of(scene, "B"));
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(a->dofs, dof_mask({0, 1, 2, 3, 4, 5}));
  EXPECT_NEAR((a->rotation_vector - Vec3(8.0 * kPi, 0.0, 0.0)).norm(), 0.0, 1e-13);
  EXPECT_NEAR((b->rotation_vector - Vec3(0.0, 8.0 * kPi, 0.0)).norm(), 0.0, 1e-13);
  EXPECT_EQ(a->displacement, Vec3(1.5, 0.0, 0.0));
  EXPECT_EQ(b->displacement, Vec3(0.0, 1.5, 0.0));
}

TEST(SceneFiles, FibresTwistingWaveAndSupports) {
  const Scene scene = read_scene(kScenesDir / "paper" / "fibres_twisting.toml");
  const Model& model = scene.model;
  ASSERT_EQ(model.beams.size(), 8u);
  EXPECT_EQ(model.nodes.size(), 8u * 31u);
  ASSERT_EQ(model.steps.size(), 3u);
  EXPECT_EQ(model.steps[0].end_time, 1.0);
  EXPECT_EQ(model.steps[1].end_time, 2.0);
  EXPECT_EQ(model.steps[2].end_time, 3.0);

  // Step 1: one uz motion per warp node, w = A sin(2π y / λ + jπ).
  const LoadStep& wave = model.steps[0];
  EXPECT_EQ(wave.motions.size(), 5u * 31u);
  for (int j = 0; j < 5; ++j) {
    const Beam& warp = model.beams[beam_of(model, "warp" + std::to_string(j))];
    EXPECT_NEAR(model.nodes[warp.nodes[0]].reference_position.x(), 0.1 + 0.2 * j, 1e-15);
    for (std::size_t k = 0; k < warp.nodes.size(); ++k) {
      const PrescribedMotion* motion = motion_of(wave, warp.nodes[k]);
      ASSERT_NE(motion, nullptr);
      EXPECT_EQ(motion->dofs, dof_mask({2}));
      const double y = static_cast<double>(k) / 30.0;
      EXPECT_NEAR(motion->displacement.z(), 0.03 * std::sin(3.0 * kPi * y + j * kPi), 1e-15);
      EXPECT_EQ(motion->displacement.x(), 0.0);
    }
    // At the weft crossings the warp is ±A: node 5 (y = 1/6), 15 (1/2), 25 (5/6).
    const double sign = j % 2 == 0 ? 1.0 : -1.0;
    EXPECT_NEAR(motion_of(wave, warp.nodes[5])->displacement.z(), 0.03 * sign, 1e-15);
    EXPECT_NEAR(motion_of(wave, warp.nodes[15])->displacement.z(), -0.03 * sign, 1e-15);
    EXPECT_NEAR(motion_of(wave, warp.nodes[25])->displacement.z(), 0.03 * sign, 1e-15);
  }
  EXPECT_TRUE(model.steps[1].motions.empty());
  EXPECT_TRUE(model.steps[1].loads.empty());

  const int c = node_of(scene, "C");
  EXPECT_NEAR((model.nodes[c].reference_position - Vec3(1.0, 0.5, 0.0)).norm(), 0.0, 1e-15);
  ASSERT_EQ(model.steps[2].motions.size(), 1u);
  EXPECT_EQ(model.steps[2].motions[0].node, c);
  EXPECT_EQ(model.steps[2].motions[0].dofs, dof_mask({3, 4, 5}));
  EXPECT_NEAR((model.steps[2].motions[0].rotation_vector - Vec3(2.0 * kPi, 0.0, 0.0)).norm(), 0.0,
              1e-14);

  ASSERT_EQ(model.supports.size(), 16u);
  int driven_weft_ends = 0;
  for (const Support& support : model.supports) {
    const std::string& beam = model.beams[model.nodes[support.node].beam].name;
    if (beam.rfind("warp", 0) == 0) {
      EXPECT_EQ(support.dofs, dof_mask({0, 1, 2, 4, 5})) << beam;
    } else {
      EXPECT_EQ(support.dofs, dof_mask({0, 1, 2, 3, 4, 5})) << beam;
      if (support.driven) {
        ++driven_weft_ends;
        EXPECT_EQ(support.node, c);
      }
    }
  }
  EXPECT_EQ(driven_weft_ends, 1);
  EXPECT_EQ(scene.contact.formulation, "msms");
  EXPECT_NEAR(scene.contact.penalty, 2.59e5, 1e-9);
}

TEST(SceneFiles, BatheBolourchiArcGeometry) {
  const Scene scene = read_scene(kScenesDir / "validation" / "bathe_bolourchi.toml");
  const Model& model = scene.model;
  const int tip = node_of(scene, "tip");
  const double r = 100.0 / std::sqrt(2.0);
  EXPECT_NEAR((model.nodes[tip].reference_position - Vec3(r, 100.0 - r, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(model.nodes.size(), 17u);
  for (const Node& node : model.nodes) {
    EXPECT_NEAR((node.reference_position - Vec3(0.0, 100.0, 0.0)).norm(), 100.0, 1e-12);
    EXPECT_NEAR((node.reference_rotation.col(1) - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  }
  ASSERT_EQ(model.steps.at(0).loads.size(), 1u);
  EXPECT_EQ(model.steps[0].loads[0].force, Vec3(0.0, 0.0, 600.0));
}

TEST(SceneFiles, RollUpMomentIsTwoPiEIOverL) {
  const Scene scene = read_scene(kScenesDir / "validation" / "roll_up_circle.toml");
  const Model& model = scene.model;
  const Element& element = model.elements.at(0);
  const double length = (model.nodes[model.beams[0].nodes.back()].reference_position -
                         model.nodes[model.beams[0].nodes.front()].reference_position)
                            .norm();
  const double moment = 2.0 * kPi * model.material_of(element).youngs_modulus *
                        model.section_of(element).inertia_1() / length;
  ASSERT_EQ(model.steps.at(0).loads.size(), 1u);
  const Vec3 applied = model.steps[0].loads[0].moment;
  EXPECT_NEAR(applied.y(), moment, 1e-9 * moment);
  EXPECT_EQ(applied.x(), 0.0);
  EXPECT_EQ(applied.z(), 0.0);
  // The moment is about local e1 (bending with I1).
  EXPECT_NEAR((model.nodes[0].reference_rotation.col(0) - Vec3::UnitY()).norm(), 0.0, 1e-15);
}

// ---------------------------------------------------------------------------
// Inline scenes: defaults, waves, and every kind of bad input

const std::string kBase = R"([[material]]
name = "m"
E = 1.0e9
nu = 0.3

[[section]]
name = "s"
a = 0.1
b = 0.05
n = 2

[[beam]]
name = "B1"
start = [0.0, 0.0, 0.0]
end = [1.0, 0.0, 0.0]
elements = 4
section = "s"
material = "m"

[[support]]
node = "B1.start"
dofs = "all"

[[monitor]]
name = "tip"
node = "B1.end"

[[step]]
name = "s1"
end_time = 1.0
substeps = 2

  [[step.load]]
  node = "B1.end"
  force = [0.0, 0.0, 1.0]
)";

/// `text` with the one occurrence of `from` replaced by `to`.
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "pattern not in the base scene: " << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "pattern not unique: " << from;
  if (at == std::string::npos) return text;
  std::string result = text;
  result.replace(at, from.size(), to);
  return result;
}

void expect_scene_error(const std::string& text, const std::string& key,
                        const std::string& message_part) {
  try {
    parse_scene(text, "inline.toml");
    ADD_FAILURE() << "no SceneError; expected key '" << key << "'";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.key(), key) << error.what();
    EXPECT_EQ(error.file(), "inline.toml");
    EXPECT_THAT(error.what(), HasSubstr(message_part));
    EXPECT_THAT(error.what(), HasSubstr("inline.toml"));
  }
}

TEST(ParseScene, BaseSceneAndDefaults) {
  const Scene scene = parse_scene(kBase, "some/dir/my_scene.toml");
  EXPECT_EQ(scene.name, "my_scene");
  EXPECT_EQ(scene.source, std::filesystem::path("some/dir/my_scene.toml"));
  const Model& model = scene.model;
  EXPECT_EQ(model.nodes.size(), 9u);
  EXPECT_EQ(model.elements[0].type, ElementType::quadratic);
  // Default b_axis for a beam along x: global z.
  EXPECT_NEAR((model.nodes[0].reference_rotation.col(1) - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_EQ(model.supports.at(0).driven, false);
  EXPECT_EQ(model.steps.at(0).adaptive, true);
  EXPECT_EQ(model.steps[0].max_bisections, 10);
  EXPECT_EQ(model.sections[0].section.shear_factor(), 1.0);
  EXPECT_EQ(scene.contact.formulation, "none");
  EXPECT_EQ(scene.model.solver.max_iterations, SolverSettings{}.max_iterations);
  EXPECT_EQ(scene.output.vtk_every, OutputSettings{}.vtk_every);
  EXPECT_EQ(model.steps[0].loads.at(0).node, 8);
  EXPECT_EQ(model.monitors.at(0).node, 8);
}

TEST(ParseScene, DefaultBAxisOfABeamAlongZIsGlobalY) {
  const Scene scene =
      parse_scene(replaced(kBase, "end = [1.0, 0.0, 0.0]", "end = [0.0, 0.0, -2.0]"), "z.toml");
  EXPECT_NEAR((scene.model.nodes[0].reference_rotation.col(1) - Vec3::UnitY()).norm(), 0.0, 1e-15);
}

TEST(ParseScene, NodeIndexReferenceAndSettings) {
  std::string text =
      replaced(kBase, "node = \"B1.end\"\n\n[[step]]", "node = \"B1.3\"\n\n[[step]]");
  text += R"(
[solver]
max_iterations = 7
residual_tolerance = 1e-3

[contact]
formulation = "ms-ms"
penalty = 5
penalty_rule = "by hand"

[contact.msms]
local_max_iterations = 3

[output]
vtk = false
surface_points_theta = 12
)";
  const Scene scene = parse_scene(text, "x.toml");
  EXPECT_EQ(scene.model.monitors.at(0).node, 3);
  EXPECT_EQ(scene.model.solver.max_iterations, 7);
  EXPECT_EQ(scene.model.solver.residual_tolerance, 1e-3);
  EXPECT_EQ(scene.contact.formulation, "msms");  // the alias is resolved
  EXPECT_EQ(scene.contact.penalty, 5.0);
  EXPECT_EQ(scene.contact.penalty_rule, "by hand");
  const SettingValue& iterations = scene.contact.tables.at("msms").at("local_max_iterations");
  EXPECT_EQ(std::get<long long>(iterations.value), 3);
  EXPECT_GT(iterations.line, 0);
  EXPECT_FALSE(scene.output.vtk);
  EXPECT_EQ(scene.output.surface_points_theta, 12);
}

TEST(ParseScene, WaveGivesOneMotionPerNodeWithTheSineValue) {
  std::string text = replaced(kBase, "dofs = \"all\"", "dofs = \"all\"\ndriven = true");
  text += R"(
  [[step.wave]]
  beam = "B1"
  component = "uy"
  amplitude = 0.2
  wavelength = 0.75
  along = "x"
  phase = 0.3
)";
  const Scene scene = parse_scene(text, "wave.toml");
  const LoadStep& step = scene.model.steps.at(0);
  ASSERT_EQ(step.motions.size(), 9u);
  for (int k = 0; k < 9; ++k) {
    const PrescribedMotion* motion = motion_of(step, k);
    ASSERT_NE(motion, nullptr);
    EXPECT_EQ(motion->dofs, dof_mask({1}));
    const double x = k / 8.0;
    EXPECT_NEAR(motion->displacement.y(), 0.2 * std::sin(2.0 * kPi * x / 0.75 + 0.3), 1e-15);
    EXPECT_EQ(motion->displacement.x(), 0.0);
    EXPECT_EQ(motion->displacement.z(), 0.0);
  }
}

TEST(ParseScene, MotionsOfOneNodeAreMergedAndAnglesConverted) {
  std::string text = replaced(kBase, "dofs = \"all\"", "dofs = \"all\"\ndriven = true");
  text += R"(
  [[step.motion]]
  node = "B1.start"
  rotation_axis = [0.0, 0.0, 2.0]
  rotation_angle_deg = 90.0

  [[step.motion]]
  node = "B1.start"
  displacement = [0.1, 0.2, 0.3]

  [[step.motion]]
  node = "B1.4"
  rotation_axis = [1.0, 0.0, 0.0]
  rotation_angle = 0.25
)";
  const Scene scene = parse_scene(text, "m.toml");
  const LoadStep& step = scene.model.steps.at(0);
  ASSERT_EQ(step.motions.size(), 2u);
  const PrescribedMotion* start = motion_of(step, 0);
  ASSERT_NE(start, nullptr);
  EXPECT_EQ(start->dofs, dof_mask({0, 1, 2, 3, 4, 5}));
  EXPECT_NEAR((start->rotation_vector - Vec3(0.0, 0.0, kPi / 2.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(start->displacement, Vec3(0.1, 0.2, 0.3));
  const PrescribedMotion* middle = motion_of(step, 4);
  ASSERT_NE(middle, nullptr);
  EXPECT_EQ(middle->dofs, dof_mask({3, 4, 5}));
  EXPECT_EQ(middle->rotation_vector, Vec3(0.25, 0.0, 0.0));
}

TEST(ParseScene, ArcBeamFromToml) {
  const std::string text = replaced(kBase, "end = [1.0, 0.0, 0.0]",
                                    "arc_center = [0.0, 2.0, 0.0]\narc_axis = [0.0, 0.0, 1.0]\n"
                                    "arc_angle_deg = 90.0");
  const Scene scene = parse_scene(text, "arc.toml");
  EXPECT_NEAR((scene.model.nodes[8].reference_position - Vec3(2.0, 2.0, 0.0)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((scene.model.nodes[8].reference_rotation.col(2) - Vec3::UnitY()).norm(), 0.0, 1e-14);
}

TEST(SceneErrors, SyntaxErrorWithLineNumber) {
  const std::string text = replaced(kBase, "elements = 4", "elements = = 4");
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(
              text.begin(), text.begin() + static_cast<long>(text.find("elements")), '\n'));
  expect_scene_error(text, "", "line " + std::to_string(line));
  expect_scene_error(text, "", "TOML syntax error");
}

TEST(SceneErrors, UnknownKeys) {
  expect_scene_error(replaced(kBase, "elements = 4", "elemnts = 4"), "beam[0].elemnts",
                     "did you mean 'elements'");
  expect_scene_error(replaced(kBase, "nu = 0.3", "nu = 0.3\npoisson = 0.3"), "material[0].poisson",
                     "unknown key 'poisson'");
  expect_scene_error(kBase + "\n[outputs]\nvtk = true\n", "outputs", "unknown key 'outputs'");
  expect_scene_error(kBase + "\n[scene]\nname = \"x\"\ndescripton = \"y\"\n", "scene.descripton",
                     "did you mean 'description'");
  expect_scene_error(
      kBase + "\n[contact]\nformulation = \"msms\"\npenalty = 1.0\npenalti_rule = \"x\"\n",
      "contact.penalti_rule", "did you mean 'penalty_rule'");
  expect_scene_error(kBase + "\n[solver]\nmax_iteration = 3\n", "solver.max_iteration",
                     "unknown key");
  expect_scene_error(kBase + "\n[output]\nvtk_evry = 3\n", "output.vtk_evry", "unknown key");
  expect_scene_error(replaced(kBase, "force = [0.0, 0.0, 1.0]", "forse = [0.0, 0.0, 1.0]"),
                     "step[0].load[0].forse", "did you mean 'force'");
  expect_scene_error(kBase + "\n  [[step.motion]]\n  node = \"B1.2\"\n  displacment = [0, 0, 1]\n",
                     "step[0].motion[0].displacment", "did you mean 'displacement'");
  expect_scene_error(kBase + "\n  [[step.wave]]\n  beam = \"B1\"\n  amplitud = 1\n",
                     "step[0].wave[0].amplitud", "did you mean 'amplitude'");
  expect_scene_error(replaced(kBase, "dofs = \"all\"", "dof = \"all\""), "support[0].dof",
                     "unknown key");
  expect_scene_error(replaced(kBase, "name = \"tip\"", "nme = \"tip\""), "monitor[0].nme",
                     "unknown key");
  expect_scene_error(replaced(kBase, "n = 2", "n = 2\nshear = 1"), "section[0].shear",
                     "unknown key");
  expect_scene_error(replaced(kBase, "substeps = 2", "substeps = 2\nsubstep = 2"),
                     "step[0].substep", "did you mean 'substeps'");
}

TEST(SceneErrors, MissingRequiredKeys) {
  expect_scene_error(replaced(kBase, "E = 1.0e9\n", ""), "material[0].E",
                     "missing required key 'E'");
  expect_scene_error(replaced(kBase, "elements = 4\n", ""), "beam[0].elements",
                     "missing required key");
  expect_scene_error(replaced(kBase, "end = [1.0, 0.0, 0.0]\n", ""), "beam[0].end",
                     "missing required key");
  expect_scene_error(replaced(kBase, "material = \"m\"\n", ""), "beam[0].material", "missing");
  expect_scene_error(replaced(kBase, "end_time = 1.0\n", ""), "step[0].end_time", "missing");
  expect_scene_error(replaced(kBase, "substeps = 2\n", ""), "step[0].substeps", "missing");
  expect_scene_error(replaced(kBase, "b = 0.05\n", ""), "section[0].b", "missing");
  expect_scene_error(replaced(kBase, "name = \"tip\"\n", ""), "monitor[0].name", "missing");
  expect_scene_error(kBase + "\n  [[step.motion]]\n  displacement = [0, 0, 1]\n",
                     "step[0].motion[0].node", "missing required key 'node'");
  expect_scene_error(kBase + "\n  [[step.motion]]\n  node = \"B1.2\"\n", "step[0].motion[0].node",
                     "needs a displacement and/or a rotation");
  expect_scene_error(
      kBase + "\n  [[step.motion]]\n  node = \"B1.2\"\n  rotation_axis = [1, 0, 0]\n",
      "step[0].motion[0].rotation_axis", "rotation_angle_deg");
  expect_scene_error(kBase +
                         "\n  [[step.wave]]\n  beam = \"B1\"\n  component = \"uz\"\n"
                         "  amplitude = 1\n  along = \"x\"\n",
                     "step[0].wave[0].wavelength", "missing");
}

TEST(SceneErrors, WrongTypes) {
  expect_scene_error(replaced(kBase, "elements = 4", "elements = \"four\""), "beam[0].elements",
                     "expected an integer, found a string");
  expect_scene_error(replaced(kBase, "elements = 4", "elements = 4.0"), "beam[0].elements",
                     "expected an integer, found a floating-point number");
  expect_scene_error(replaced(kBase, "E = 1.0e9", "E = \"1e9\""), "material[0].E",
                     "expected a number, found a string");
  expect_scene_error(replaced(kBase, "start = [0.0, 0.0, 0.0]", "start = [0.0, 0.0]"),
                     "beam[0].start", "expected an array of 3 numbers");
  expect_scene_error(replaced(kBase, "start = [0.0, 0.0, 0.0]", "start = [0.0, \"a\", 0.0]"),
                     "beam[0].start", "expected a number, found a string");
  expect_scene_error(replaced(kBase, "name = \"B1\"", "name = 1"), "beam[0].name",
                     "expected a string, found an integer");
  expect_scene_error(replaced(kBase, "dofs = \"all\"", "dofs = \"all\"\ndriven = 1"),
                     "support[0].driven", "expected a boolean");
  expect_scene_error(replaced(kBase, "dofs = \"all\"", "dofs = [\"ux\", \"uq\"]"),
                     "support[0].dofs", "found 'uq'");
  expect_scene_error(replaced(kBase, "dofs = \"all\"", "dofs = \"every\""), "support[0].dofs",
                     "expected \"all\"");
  expect_scene_error(replaced(kBase, "dofs = \"all\"", "dofs = [\"ux\", \"ux\"]"),
                     "support[0].dofs", "listed twice");
  expect_scene_error(replaced(kBase, "[[material]]", "[material]"), "material",
                     "expected an array of tables [[material]]");
  expect_scene_error(replaced(kBase, "section = \"s\"\nmaterial",
                              "section = \"s\"\nelement_type = \"cubic\"\nmaterial"),
                     "beam[0].element_type", "expected \"linear\" or \"quadratic\"");
}

TEST(SceneErrors, NamesMustResolveAndBeUnique) {
  expect_scene_error(replaced(kBase, "section = \"s\"", "section = \"t\""), "beam[0].section",
                     "unknown section 't'");
  expect_scene_error(replaced(kBase, "material = \"m\"", "material = \"steel\""),
                     "beam[0].material", "unknown material 'steel'");
  expect_scene_error(replaced(kBase, "[[section]]",
                              "[[material]]\nname = \"m\"\nE = 1.0\nnu = 0.0\n\n[[section]]"),
                     "material[1].name", "duplicate material name 'm'");
  expect_scene_error(
      replaced(kBase, "[[support]]",
               "[[beam]]\nname = \"B1\"\nstart = [0, 1, 0]\nend = [1, 1, 0]\nelements = 1\n"
               "section = \"s\"\nmaterial = \"m\"\n\n[[support]]"),
      "beam[1].name", "duplicate beam name 'B1'");
  expect_scene_error(
      replaced(kBase, "[[step]]", "[[monitor]]\nname = \"tip\"\nnode = \"B1.1\"\n\n[[step]]"),
      "monitor[1].name", "duplicate monitor name 'tip'");
  expect_scene_error(kBase + "\n[[step]]\nname = \"s1\"\nend_time = 2.0\nsubsteps = 1\n",
                     "step[1].name", "duplicate step name 's1'");
  expect_scene_error(replaced(kBase, "name = \"B1\"", "name = \"B.1\""), "beam[0].name",
                     "must not contain '.'");
}

TEST(SceneErrors, OutOfRangeValues) {
  expect_scene_error(replaced(kBase, "n = 2", "n = 1.5"), "section[0].n", "found 1.5");
  expect_scene_error(replaced(kBase, "a = 0.1", "a = 0.0"), "section[0].a", "a > 0");
  expect_scene_error(replaced(kBase, "b = 0.05", "b = -0.05"), "section[0].b", "found -0.05");
  expect_scene_error(replaced(kBase, "n = 2", "n = 2\nshear_factor = 0"), "section[0].shear_factor",
                     "> 0");
  expect_scene_error(replaced(kBase, "E = 1.0e9", "E = 0"), "material[0].E", "E > 0");
  expect_scene_error(replaced(kBase, "E = 1.0e9", "E = -2e11"), "material[0].E", "found -2e+11");
  expect_scene_error(replaced(kBase, "nu = 0.3", "nu = 0.5"), "material[0].nu", "(-1, 0.5)");
  expect_scene_error(replaced(kBase, "nu = 0.3", "nu = -1.0"), "material[0].nu", "found -1");
  expect_scene_error(replaced(kBase, "end = [1.0, 0.0, 0.0]", "end = [0.0, 0.0, 0.0]"),
                     "beam[0].end", "zero-length");
  expect_scene_error(replaced(kBase, "elements = 4", "elements = 0"), "beam[0].elements",
                     "found 0");
  expect_scene_error(
      replaced(kBase, "material = \"m\"", "material = \"m\"\nb_axis = [-2.0, 0.0, 0.0]"),
      "beam[0].b_axis", "parallel to the beam axis");
  expect_scene_error(
      replaced(kBase, "material = \"m\"", "material = \"m\"\nb_axis = [0.0, 0.0, 0.0]"),
      "beam[0].b_axis", "non-zero");
  expect_scene_error(replaced(kBase, "substeps = 2", "substeps = 0"), "step[0].substeps",
                     "found 0");
  expect_scene_error(replaced(kBase, "end_time = 1.0", "end_time = 0.0"), "step[0].end_time",
                     "end_time > 0");
  expect_scene_error(kBase + "\n[output]\nvtk_every = 0\n", "output.vtk_every", "found 0");
  expect_scene_error(kBase + "\n[solver]\nresidual_tolerance = -1\n", "solver.residual_tolerance",
                     "> 0");
  expect_scene_error(
      replaced(kBase, "end = [1.0, 0.0, 0.0]",
               "end = [1.0, 0.0, 0.0]\narc_center = [0, 1, 0]\narc_axis = [0, 0, 1]\n"
               "arc_angle_deg = 10"),
      "beam[0].end", "not both");
  expect_scene_error(replaced(kBase, "end = [1.0, 0.0, 0.0]",
                              "arc_center = [0, 1, 0]\narc_axis = [0, 1, 0]\narc_angle_deg = 10"),
                     "beam[0].arc_axis", "orthogonal");
  expect_scene_error(replaced(kBase, "end = [1.0, 0.0, 0.0]",
                              "arc_center = [0, 1, 0]\narc_axis = [0, 0, 1]\narc_angle_deg = 0"),
                     "beam[0].arc_angle_deg", "non-zero");
}

TEST(SceneErrors, NonFiniteNumbers) {
  expect_scene_error(replaced(kBase, "E = 1.0e9", "E = nan"), "material[0].E", "finite");
  expect_scene_error(replaced(kBase, "start = [0.0, 0.0, 0.0]", "start = [0.0, inf, 0.0]"),
                     "beam[0].start", "finite");
  expect_scene_error(replaced(kBase, "force = [0.0, 0.0, 1.0]", "force = [0.0, 0.0, -inf]"),
                     "step[0].load[0].force", "finite");
  expect_scene_error(replaced(kBase, "end_time = 1.0", "end_time = nan"), "step[0].end_time",
                     "finite");
}

TEST(SceneErrors, NodeReferences) {
  expect_scene_error(
      replaced(kBase, "node = \"B1.end\"\n\n[[step]]", "node = \"B2.end\"\n\n[[step]]"),
      "monitor[0].node", "unknown beam 'B2'");
  // 4 quadratic elements: 9 nodes, indices 0..8.
  EXPECT_NO_THROW(parse_scene(
      replaced(kBase, "node = \"B1.end\"\n\n[[step]]", "node = \"B1.8\"\n\n[[step]]"), "ok.toml"));
  expect_scene_error(
      replaced(kBase, "node = \"B1.end\"\n\n[[step]]", "node = \"B1.9\"\n\n[[step]]"),
      "monitor[0].node", "out of range");
  expect_scene_error(
      replaced(kBase, "node = \"B1.end\"\n\n[[step]]", "node = \"B1.middle\"\n\n[[step]]"),
      "monitor[0].node", "BEAM.<index>");
  expect_scene_error(replaced(kBase, "node = \"B1.end\"\n\n[[step]]", "node = \"B1\"\n\n[[step]]"),
                     "monitor[0].node", "BEAM.start");
  expect_scene_error(replaced(kBase, "node = \"B1.start\"", "node = \"B1.-1\""), "support[0].node",
                     "BEAM.<index>");
  expect_scene_error(replaced(kBase, "node = \"B1.start\"", "node = \"X.start\""),
                     "support[0].node", "unknown beam 'X'");
  expect_scene_error(replaced(kBase, "  node = \"B1.end\"\n  force", "  node = \"B1.12\"\n  force"),
                     "step[0].load[0].node", "out of range");
  expect_scene_error(kBase + "\n  [[step.motion]]\n  node = \"Bx.2\"\n  displacement = [0, 0, 1]\n",
                     "step[0].motion[0].node", "unknown beam 'Bx'");
  expect_scene_error(kBase +
                         "\n  [[step.wave]]\n  beam = \"Bx\"\n  component = \"uz\"\n"
                         "  amplitude = 1\n  wavelength = 1\n  along = \"x\"\n",
                     "step[0].wave[0].beam", "unknown beam 'Bx'");
  expect_scene_error(replaced(kBase, "[[monitor]]",
                              "[[support]]\nnode = \"B1.0\"\ndofs = [\"rz\"]\n\n[[monitor]]"),
                     "support[1].node", "already held by support[0]");
}

TEST(SceneErrors, ClampedDofMovedByAStep) {
  const std::string motion =
      "\n  [[step.motion]]\n  node = \"B1.start\"\n  displacement = [0, 0, 1]\n";
  expect_scene_error(kBase + motion, "step[0].motion[0].node", "clamped support support[0]");
  EXPECT_NO_THROW(parse_scene(
      replaced(kBase, "dofs = \"all\"", "dofs = \"all\"\ndriven = true") + motion, "ok.toml"));
  // Only the rotations are clamped: a displacement is fine, a rotation is not.
  const std::string rotations_only =
      replaced(kBase, "dofs = \"all\"", "dofs = [\"rx\", \"ry\", \"rz\"]");
  EXPECT_NO_THROW(parse_scene(rotations_only + motion, "ok.toml"));
  expect_scene_error(rotations_only +
                         "\n  [[step.motion]]\n  node = \"B1.start\"\n  rotation_axis = [0, 0, 1]\n"
                         "  rotation_angle_deg = 30\n",
                     "step[0].motion[0].node", "DOF rx of node B1.0");
  const std::string wave =
      "\n  [[step.wave]]\n  beam = \"B1\"\n  component = \"uz\"\n  amplitude = 1\n"
      "  wavelength = 1\n  along = \"x\"\n";
  expect_scene_error(kBase + wave, "step[0].wave[0].beam", "clamped support");
  // The same DOF prescribed twice in one step.
  const std::string driven = replaced(kBase, "dofs = \"all\"", "dofs = \"all\"\ndriven = true");
  expect_scene_error(driven + motion + wave, "step[0].wave[0].beam",
                     "already prescribed in this step by step[0].motion[0]");
  // A load on a held DOF has no effect.
  expect_scene_error(
      replaced(kBase, "  node = \"B1.end\"\n  force", "  node = \"B1.start\"\n  force"),
      "step[0].load[0].force", "no effect");
}

TEST(SceneErrors, StepsAndTimes) {
  const std::size_t step_at = kBase.find("[[step]]");
  expect_scene_error(kBase.substr(0, step_at), "step", "at least one [[step]]");
  expect_scene_error(kBase + "\n[[step]]\nname = \"s2\"\nend_time = 1.0\nsubsteps = 1\n",
                     "step[1].end_time", "strictly increasing");
  expect_scene_error(kBase + "\n[[step]]\nname = \"s2\"\nend_time = 0.5\nsubsteps = 1\n",
                     "step[1].end_time", "found 0.5");
  EXPECT_NO_THROW(parse_scene(kBase + "\n[[step]]\nend_time = 2.0\nsubsteps = 1\n", "ok.toml"));
}

TEST(SceneErrors, ContactSettings) {
  expect_scene_error(kBase + "\n[contact]\nformulation = \"msms\"\npenalty = 0.0\n",
                     "contact.penalty", "penalty > 0");
  expect_scene_error(kBase + "\n[contact]\nformulation = \"msms\"\npenalty = -1e9\n",
                     "contact.penalty", "found -1000000000");
  expect_scene_error(kBase + "\n[contact]\nformulation = \"msms\"\n", "contact.penalty",
                     "missing required key 'penalty'");
  expect_scene_error(kBase + "\n[contact]\nformulation = \"mortar\"\npenalty = 1.0\n",
                     "contact.formulation", "unknown formulation 'mortar'");
  // The name is checked before any parameter.
  expect_scene_error(kBase + "\n[contact]\nformulation = \"msmss\"\npenalty = -1.0\n",
                     "contact.formulation", "(did you mean 'msms'?)");
  // A formulation's own table: keys, types and ranges, with "did you mean".
  const std::string msms = kBase + "\n[contact]\nformulation = \"msms\"\npenalty = 1e9\n";
  expect_scene_error(msms + "\n[contact.msms]\nlocal_tolerence = 1e-10\n",
                     "contact.msms.local_tolerence", "did you mean 'local_tolerance'?");
  expect_scene_error(msms + "\n[contact.msms]\nlocal_max_iterations = 2.5\n",
                     "contact.msms.local_max_iterations", "expected an integer");
  expect_scene_error(msms + "\n[contact.msms]\nlocal_max_iterations = 0\n",
                     "contact.msms.local_max_iterations", "found 0");
  expect_scene_error(msms + "\n[contact.msms]\npenalty = -3\n", "contact.msms.penalty",
                     "expected a number > 0");
  expect_scene_error(msms + "\n[contact.mortar]\npenalty = 3\n", "contact.mortar",
                     "unknown key 'mortar'");
  // Its own penalty replaces the [contact] one.
  EXPECT_NO_THROW(parse_scene(
      kBase + "\n[contact]\nformulation = \"msms\"\n\n[contact.msms]\npenalty = 1e9\n", "ok.toml"));
  // A table of a formulation that is not selected is checked too, without a penalty.
  expect_scene_error(kBase + "\n[contact]\n\n[contact.msms]\nlocal_tolerance = -1\n",
                     "contact.msms.local_tolerance", "expected a number in");
  EXPECT_NO_THROW(parse_scene(kBase + "\n[contact]\nformulation = \"none\"\n", "ok.toml"));
}

// Magnitudes that would overflow squared distances or the broad phase's inflated
// bounding boxes (a margin of 1e154, a semi-axis of 1e300 crashed FCL) are rejected
// with the bound in the message; 1e50 itself is accepted.
TEST(SceneLimits, MagnitudesAboveTheBoundAreRejected) {
  expect_scene_error(replaced(kBase, "a = 0.1", "a = 1e300"), "section[0].a",
                     "magnitude at most 1e+50");
  expect_scene_error(replaced(kBase, "a = 0.1", "a = 1e300"), "section[0].a", "found 1e+300");
  expect_scene_error(replaced(kBase, "start = [0.0, 0.0, 0.0]", "start = [0.0, -2e50, 0.0]"),
                     "beam[0].start", "magnitude at most");
  expect_scene_error(replaced(kBase, "force = [0.0, 0.0, 1.0]", "force = [0.0, 0.0, 1e51]"),
                     "step[0].load[0].force", "magnitude at most");
  const std::string msms = kBase + "\n[contact]\nformulation = \"msms\"\n";
  expect_scene_error(msms + "penalty = 1e9\nmargin = 1e154\n", "contact.margin", "found 1e+154");
  expect_scene_error(msms + "penalty = 1e60\n", "contact.penalty", "magnitude at most");
  // A formulation's own table (read as raw values) gets the same bound and the line.
  expect_scene_error(msms + "\n[contact.msms]\npenalty = 1e200\n", "contact.msms.penalty",
                     "found 1e+200 (line");
  expect_scene_error(msms + "\n[contact.msms]\npenalty = inf\n", "contact.msms.penalty",
                     "expected a finite number");
  const Scene at_bound = parse_scene(msms + "penalty = 1e9\nmargin = 1e50\n", "ok.toml");
  EXPECT_EQ(at_bound.contact.margin, 1e50);
}

TEST(SceneLimits, ElementCountAboveTheLimitNamesTheKeyAndHowToRaiseIt) {
  const std::string two_beams = kBase +
                                "\n[[beam]]\nname = \"B2\"\nstart = [0.0, 1.0, 0.0]\n"
                                "end = [1.0, 1.0, 0.0]\nelements = 199997\nsection = \"s\"\n"
                                "material = \"m\"\n";
  // 4 + 199996 = 200000 elements: at the default limit.
  EXPECT_EQ(SceneLimits{}.max_elements, 200000);
  const std::string at_limit = replaced(two_beams, "elements = 199997", "elements = 199996");
  EXPECT_EQ(parse_scene(at_limit + "\n[output]\nvtk = false\n", "ok.toml").model.elements.size(),
            200000u);
  // One more: reported at the beam that crosses the limit, with the way to raise it.
  expect_scene_error(two_beams, "beam[1].elements", "200001 elements up to here");
  expect_scene_error(two_beams, "beam[1].elements", "above the limit of 200000");
  expect_scene_error(two_beams, "beam[1].elements", "[limits] max_elements = N");
  const Scene raised = parse_scene(
      two_beams + "\n[limits]\nmax_elements = 200001\n\n[output]\nvtk = false\n", "ok.toml");
  EXPECT_EQ(raised.model.elements.size(), 200001u);
  EXPECT_EQ(raised.limits.max_elements, 200001);
  // A refinement that crosses the limit says so.
  SceneOverrides refine;
  refine.refine = SceneOverrides::Factor{2, OverrideOrigin{"command line", "--refine", 0}};
  try {
    parse_scene(replaced(kBase, "elements = 4", "elements = 100001"), "inline.toml", refine);
    ADD_FAILURE() << "no SceneError for 200002 refined elements";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.file(), "command line");
    EXPECT_EQ(error.key(), "--refine");
    EXPECT_THAT(error.what(), HasSubstr("factor 2 makes beam[0].elements of scene inline.toml "
                                        "200002 (200002 elements up to there)"));
    EXPECT_THAT(error.what(), HasSubstr("[limits] max_elements = N"));
  }
  // The per-beam ceiling cannot be raised.
  expect_scene_error(replaced(kBase, "elements = 4", "elements = 1000000001"), "beam[0].elements",
                     "[1, 1000000000]");
}

TEST(SceneLimits, SubstepsAboveTheLimit) {
  EXPECT_EQ(SceneLimits{}.max_substeps, 100000);
  const std::string two_steps =
      kBase + "\n[[step]]\nname = \"s2\"\nend_time = 2.0\nsubsteps = 99999\n";
  EXPECT_NO_THROW(
      parse_scene(replaced(two_steps, "substeps = 99999", "substeps = 99998"), "ok.toml"));
  expect_scene_error(two_steps, "step[1].substeps", "100001 sub-steps up to here");
  expect_scene_error(two_steps, "step[1].substeps", "[limits] max_substeps = N");
  EXPECT_NO_THROW(parse_scene(two_steps + "\n[limits]\nmax_substeps = 100001\n", "ok.toml"));
  SceneOverrides factor;
  factor.substeps = SceneOverrides::Factor{50001, OverrideOrigin{"command line", "--x", 0}};
  try {
    parse_scene(kBase, "inline.toml", factor);
    ADD_FAILURE() << "no SceneError for 100002 sub-steps";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.file(), "command line");
    EXPECT_EQ(error.key(), "--x");
    EXPECT_THAT(error.what(), HasSubstr("factor 50001 makes step[0].substeps of scene inline.toml "
                                        "100002 (100002 sub-steps up to there)"));
  }
}

TEST(SceneLimits, LimitsTableIsValidated) {
  expect_scene_error(kBase + "\n[limits]\nmax_element = 10\n", "limits.max_element",
                     "did you mean 'max_elements'?");
  expect_scene_error(kBase + "\n[limits]\nmax_elements = 0\n", "limits.max_elements",
                     "expected an integer in [1, 1000000000], found 0");
  expect_scene_error(kBase + "\n[limits]\nmax_output_mb = 1e3\n", "limits.max_output_mb",
                     "expected an integer");
  // A lowered limit applies too.
  expect_scene_error(kBase + "\n[limits]\nmax_elements = 3\n", "beam[0].elements",
                     "above the limit of 3");
}

TEST(SceneLimits, EstimatedVtkOutputAboveTheLimit) {
  // 4 elements × 5 stations × 24 points (120 B) + 4 × 4 × 24 cells (40 B) = 72960 B per
  // file; 2 sub-steps: 3 files.
  Scene scene = parse_scene(kBase, "inline.toml");
  EXPECT_NEAR(estimated_vtk_output_mb(scene.model, scene.output), 3 * 72960 / 1e6, 1e-12);
  EXPECT_NO_THROW(check_output_limit(scene));
  // surface_points_theta = 24000 instead of 24 on 100 000 elements: about 1.8 TB per
  // file, 3 files.
  Scene typo = parse_scene(replaced(kBase, "elements = 4", "elements = 100000") +
                               "\n[output]\nsurface_points_theta = 24000\n",
                           "inline.toml");
  EXPECT_GT(estimated_vtk_output_mb(typo.model, typo.output), 5e6);
  try {
    check_output_limit(typo);
    ADD_FAILURE() << "no SceneError for the output estimate";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.key(), "limits.max_output_mb");
    EXPECT_EQ(error.file(), "inline.toml");
    EXPECT_THAT(error.what(), HasSubstr("above the limit of 10000 MB"));
    EXPECT_THAT(error.what(), HasSubstr("--no-vtk"));
    EXPECT_THAT(error.what(), HasSubstr("[limits] max_output_mb = N"));
  }
  typo.output.vtk = false;
  EXPECT_EQ(estimated_vtk_output_mb(typo.model, typo.output), 0.0);
  EXPECT_NO_THROW(check_output_limit(typo));
  typo.output.vtk = true;
  typo.limits.max_output_mb = 6000000;
  EXPECT_NO_THROW(check_output_limit(typo));
}

TEST(SceneErrors, MissingFileAndNoBeams) {
  try {
    read_scene(kScenesDir / "does_not_exist.toml");
    ADD_FAILURE() << "no SceneError for a missing file";
  } catch (const SceneError& error) {
    EXPECT_THAT(error.what(), HasSubstr("does_not_exist.toml"));
    EXPECT_THAT(error.what(), HasSubstr("cannot open"));
  }
  const std::size_t beam_at = kBase.find("[[beam]]");
  const std::size_t support_at = kBase.find("[[support]]");
  const std::size_t monitor_at = kBase.find("[[monitor]]");
  const std::size_t step_at = kBase.find("[[step]]");
  const std::string no_beams = kBase.substr(0, beam_at) + kBase.substr(step_at);
  ASSERT_LT(beam_at, support_at);
  ASSERT_LT(support_at, monitor_at);
  expect_scene_error(replaced(no_beams, "  node = \"B1.end\"\n  force = [0.0, 0.0, 1.0]\n", ""),
                     "beam", "at least one [[beam]]");
}

}  // namespace
}  // namespace bc
