// Tests of the run recorder (benchmarks/harness/run_output.hpp): the CSV headers
// and rows, monitor values, summary.json, the dropping and counting of non-finite
// values, the VTU tessellation of the beam surfaces (docs/formulation.md (3.6)) and the
// atomic writing of every file; a NaN injected into the solve is bisected, reported
// and never written.
#include "benchmarks/harness/run_output.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "beams/force_contribution.hpp"
#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

namespace fs = std::filesystem;

constexpr double kSemiAxisA = 0.3;
constexpr double kSemiAxisB = 0.1;
constexpr int kPointsTheta = 8;
constexpr int kPointsZeta = 3;

/// Section frame → global with local e1, e2, e3 on the given global axes.
Mat3 frame(const Vec3& e1, const Vec3& e2, const Vec3& e3) {
  Mat3 r;
  r.col(0) = e1;
  r.col(1) = e2;
  r.col(2) = e3;
  return r;
}

/// Two beams with an elliptic section (a = 0.3, b = 0.1): "lower" along global x from
/// (0,0,0) to (2,0,0), two quadratic elements (nodes 0–4); "upper" along global y
/// from (1,−1,0.5) to (1,1,0.5), one linear element (nodes 5, 6). Monitors "tip"
/// (node 4) and "root" (node 0).
Scene make_scene(int vtk_every = 2) {
  Scene scene;
  scene.name = "recorder_fixture";
  Model& model = scene.model;
  model.materials.push_back({"steel", 2.0e11, 0.3});
  model.sections.push_back({"ellipse", SuperellipseSection(kSemiAxisA, kSemiAxisB, 2.0)});

  const Mat3 lower_frame = frame(Vec3::UnitY(), Vec3::UnitZ(), Vec3::UnitX());
  for (int i = 0; i < 5; ++i) {
    model.nodes.push_back({Vec3(0.5 * i, 0.0, 0.0), lower_frame, 0});
  }
  model.elements.push_back({ElementType::quadratic, {0, 2, 1}, 0, 0});
  model.elements.push_back({ElementType::quadratic, {2, 4, 3}, 0, 1});
  model.beams.push_back({"lower", 0, 0, {0, 1, 2, 3, 4}, {0, 1}});

  const Mat3 upper_frame = frame(Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY());
  model.nodes.push_back({Vec3(1.0, -1.0, 0.5), upper_frame, 1});
  model.nodes.push_back({Vec3(1.0, 1.0, 0.5), upper_frame, 1});
  model.elements.push_back({ElementType::linear, {5, 6, -1}, 1, 0});
  model.beams.push_back({"upper", 0, 0, {5, 6}, {2}});

  model.monitors.push_back({"tip", 4});
  model.monitors.push_back({"root", 0});

  scene.output.vtk = true;
  scene.output.vtk_every = vtk_every;
  scene.output.vtk_format = VtkFormat::ascii;  // the tests below read the text
  scene.output.surface_points_theta = kPointsTheta;
  scene.output.surface_points_zeta = kPointsZeta;
  return scene;
}

ContactReport make_contact(int element_a, double gap, LocalStatus status) {
  ContactReport contact;
  contact.beam_a = 0;
  contact.element_a = element_a;
  contact.beam_b = 1;
  contact.element_b = 0;
  contact.zeta_a = 0.125;
  contact.theta_a = 1.5;
  contact.zeta_b = -0.25;
  contact.theta_b = 4.75;
  contact.gap = gap;
  contact.point_a = Vec3(1.0, 0.0, 0.1);
  contact.point_b = Vec3(1.0, 0.0, 0.2);
  contact.force_on_a = Vec3(0.5, -1.25, -300.0);
  contact.status = status;
  contact.local_iterations = 7;
  return contact;
}

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("run_output_test_" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();  // a trailing empty field
  return fields;
}

double field_value(const std::string& field) {
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a number: '" << field << "'";
  return value;
}

/// Every token of a file that parses completely as a number must be finite.
int count_nonfinite_tokens(const std::string& text) {
  int count = 0;
  std::string token;
  const auto flush = [&] {
    if (token.empty()) return;
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end != token.c_str() && *end == '\0' && !std::isfinite(value)) ++count;
    token.clear();
  };
  for (char ch : text) {
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+') {
      token += ch;
    } else {
      flush();
    }
  }
  flush();
  return count;
}

/// Integer attribute `name="..."` of the first element holding it.
long xml_attribute(const std::string& xml, const std::string& name) {
  const std::string key = name + "=\"";
  const std::size_t at = xml.find(key);
  EXPECT_NE(at, std::string::npos) << name;
  if (at == std::string::npos) return -1;
  return std::stol(xml.substr(at + key.size()));
}

/// Numbers of the DataArray that follows the first occurrence of `marker`.
std::vector<double> data_array(const std::string& xml, const std::string& marker) {
  const std::size_t at = xml.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  if (at == std::string::npos) return {};
  const std::size_t open = xml.find("<DataArray", at);
  const std::size_t begin = xml.find('>', open) + 1;
  const std::size_t end = xml.find("</DataArray>", begin);
  std::istringstream stream(xml.substr(begin, end - begin));
  std::vector<double> values;
  for (double v; stream >> v;) values.push_back(v);
  return values;
}

Vec3 point_at(const std::vector<double>& xyz, long index) {
  return Vec3(xyz[3 * index], xyz[3 * index + 1], xyz[3 * index + 2]);
}

std::vector<double> array_named(const std::string& xml, const std::string& name) {
  const std::string key = "Name=\"" + name + "\"";
  const std::size_t at = xml.find(key);
  EXPECT_NE(at, std::string::npos) << name;
  if (at == std::string::npos) return {};
  const std::size_t begin = xml.find('>', at) + 1;
  const std::size_t end = xml.find("</DataArray>", begin);
  std::istringstream stream(xml.substr(begin, end - begin));
  std::vector<double> values;
  for (double v; stream >> v;) values.push_back(v);
  return values;
}

std::vector<fs::path> files_ending_with(const fs::path& dir, const std::string& suffix) {
  std::vector<fs::path> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      found.push_back(entry.path());
    }
  }
  return found;
}

SolveResult converged_result(int substeps, double final_time) {
  SolveResult result;
  result.converged = true;
  result.substeps = substeps;
  result.bisections = 1;
  result.newton_iterations = 9;
  result.final_time = final_time;
  result.assembly_time_s = 0.5;
  result.linear_solve_time_s = 0.25;
  return result;
}

/// Three sub-steps with 3, 2, 4 Newton iterations and 0, 1, 2 contacts.
void record_three_substeps(RunRecorder& recorder, const Model& model) {
  const std::vector<int> iterations{3, 2, 4};
  const std::vector<NodeReaction> reactions(model.nodes.size());
  ModelState state = initial_state(model);
  for (int s = 1; s <= 3; ++s) {
    const double time = 0.25 * s;
    for (int i = 1; i <= iterations[s - 1]; ++i) {
      recorder.record_iteration({s, time, i, std::pow(10.0, -2 * i), std::pow(10.0, -3 * i)});
    }
    std::vector<ContactReport> contacts;
    for (int c = 0; c < s - 1; ++c)
      contacts.push_back(make_contact(c, -1e-4 * (c + 1), LocalStatus::converged));
    recorder.record_substep({s, time, iterations[s - 1], true, s == 2 ? 1 : 0}, state, reactions,
                            contacts);
  }
}

TEST(RunRecorder, CsvHeadersAreExactAndRowsAreCounted) {
  const Scene scene = make_scene();
  const fs::path dir = fresh_directory("headers");
  RunRecorder recorder(scene, dir, "msms");
  record_three_substeps(recorder, scene.model);
  recorder.finish(converged_result(3, 0.75), nullptr, 1.0);

  const std::vector<std::string> newton = read_lines(dir / "newton.csv");
  ASSERT_EQ(newton.size(), 1u + 9u);
  EXPECT_EQ(newton[0], "substep,time,iteration,l_error,d_error");
  EXPECT_EQ(newton[1], "1,0.25,1,0.01,0.001");

  const std::vector<std::string> steps = read_lines(dir / "steps.csv");
  ASSERT_EQ(steps.size(), 1u + 3u);
  EXPECT_EQ(steps[0], "substep,time,iterations,converged,bisections");
  EXPECT_EQ(steps[2], "2,0.5,2,1,1");

  const std::vector<std::string> monitors = read_lines(dir / "monitors.csv");
  ASSERT_EQ(monitors.size(), 1u + 1u + 3u);
  EXPECT_EQ(
      monitors[0],
      "time,tip.ux,tip.uy,tip.uz,tip.rx,tip.ry,tip.rz,tip.fx,tip.fy,tip.fz,tip.mx,tip.my,tip.mz,"
      "root.ux,root.uy,root.uz,root.rx,root.ry,root.rz,root.fx,root.fy,root.fz,root.mx,"
      "root.my,root.mz");
  EXPECT_EQ(monitors[1], "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0");

  const std::vector<std::string> contacts = read_lines(dir / "contacts.csv");
  ASSERT_EQ(contacts.size(), 1u + 0u + 1u + 2u);
  EXPECT_EQ(contacts[0],
            "substep,time,beam_a,element_a,beam_b,element_b,point,zeta_a,theta_a,zeta_b,theta_b,"
            "gap,fx,fy,fz,x,y,z,status,local_iterations,verified_gap,verify_disagreement,"
            "verify_tolerance,verify_method");
  for (std::size_t r = 1; r < contacts.size(); ++r) {
    const std::vector<std::string> fields = split_csv(contacts[r]);
    ASSERT_EQ(fields.size(), 24u);
    // Not verifying: the verify columns are blank.
    for (std::size_t f = 20; f < 24; ++f) EXPECT_EQ(fields[f], "") << r;
  }
}

TEST(RunRecorder, MonitorRowsHoldDisplacementRotationAndReactions) {
  const Scene scene = make_scene();
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("monitors");
  RunRecorder recorder(scene, dir, "none");

  ModelState state = initial_state(model);
  const Vec3 tip_displacement(0.1, -0.2, 0.3125);
  const Vec3 tip_rotation(0.01, 0.02, -3.0 * std::numbers::pi);
  state.position_converged[4] += tip_displacement;
  state.rotation_total[4] = tip_rotation;
  std::vector<NodeReaction> reactions(model.nodes.size());
  reactions[0].force = Vec3(1.5, -2.5, 3.5e6);
  reactions[0].moment = Vec3(0.25, -1.0 / 3.0, 7.0);
  recorder.record_substep({1, 0.5, 3, true, 0}, state, reactions, {});
  recorder.finish(converged_result(1, 0.5), nullptr, 0.1);

  const std::vector<std::string> rows = read_lines(dir / "monitors.csv");
  ASSERT_EQ(rows.size(), 3u);
  const std::vector<std::string> fields = split_csv(rows[2]);
  ASSERT_EQ(fields.size(), 25u);
  std::vector<double> values;
  for (const std::string& field : fields) values.push_back(field_value(field));
  EXPECT_DOUBLE_EQ(values[0], 0.5);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(values[1 + k], tip_displacement[k], 1e-14) << k;
    EXPECT_NEAR(values[4 + k], tip_rotation[k], 1e-13) << k;
    EXPECT_EQ(values[7 + k], 0.0) << k;  // tip is free: no reaction
    EXPECT_EQ(values[10 + k], 0.0) << k;
    EXPECT_EQ(values[13 + k], 0.0) << k;  // root did not move
    EXPECT_EQ(values[16 + k], 0.0) << k;
    EXPECT_NEAR(values[19 + k], reactions[0].force[k], 1e-14 * std::abs(reactions[0].force[k]));
    EXPECT_NEAR(values[22 + k], reactions[0].moment[k], 1e-14 * std::abs(reactions[0].moment[k]));
  }
  EXPECT_FALSE(fs::exists(dir / "contacts.csv"));
}

TEST(RunRecorder, ContactRowsNameBeamsAndStatus) {
  const Scene scene = make_scene();
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("contacts");
  RunRecorder recorder(scene, dir, "point_to_point");
  ContactReport contact = make_contact(1, -2.5e-5, LocalStatus::near_parallel);
  contact.point = 2;
  contact.theta_b.reset();  // e.g. a centerline formulation on B
  recorder.record_substep({1, 0.125, 2, true, 0}, initial_state(model),
                          std::vector<NodeReaction>(model.nodes.size()), {contact});
  recorder.finish(converged_result(1, 0.125), nullptr, 0.1);

  const std::vector<std::string> rows = read_lines(dir / "contacts.csv");
  ASSERT_EQ(rows.size(), 2u);
  const std::vector<std::string> f = split_csv(rows[1]);
  ASSERT_EQ(f.size(), 24u);
  EXPECT_EQ(f[0], "1");
  EXPECT_DOUBLE_EQ(field_value(f[1]), 0.125);
  EXPECT_EQ(f[2], "lower");
  EXPECT_EQ(f[3], "1");
  EXPECT_EQ(f[4], "upper");
  EXPECT_EQ(f[5], "0");
  EXPECT_EQ(f[6], "2");
  EXPECT_DOUBLE_EQ(field_value(f[7]), contact.zeta_a);
  EXPECT_DOUBLE_EQ(field_value(f[8]), *contact.theta_a);
  EXPECT_DOUBLE_EQ(field_value(f[9]), contact.zeta_b);
  EXPECT_EQ(f[10], "");  // no θ on B: an empty field, never NaN
  EXPECT_DOUBLE_EQ(field_value(f[11]), contact.gap);
  EXPECT_DOUBLE_EQ(field_value(f[12]), contact.force_on_a.x());
  EXPECT_DOUBLE_EQ(field_value(f[13]), contact.force_on_a.y());
  EXPECT_DOUBLE_EQ(field_value(f[14]), contact.force_on_a.z());
  EXPECT_DOUBLE_EQ(field_value(f[15]), contact.point_a.x());
  EXPECT_DOUBLE_EQ(field_value(f[16]), contact.point_a.y());
  EXPECT_DOUBLE_EQ(field_value(f[17]), contact.point_a.z());
  EXPECT_EQ(f[18], std::string(to_string(LocalStatus::near_parallel)));
  EXPECT_EQ(f[19], "7");
}

TEST(RunRecorder, VerificationCountsCertificatesAndFillsTheVerifyColumns) {
  const Scene scene = make_scene();
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("verification");
  RunRecorder recorder(scene, dir, "msms");
  recorder.enable_verification();
  const std::vector<ContactReport> contacts{make_contact(1, -2.5e-5, LocalStatus::converged),
                                            make_contact(1, -1e-5, LocalStatus::converged),
                                            make_contact(1, 3e-5, LocalStatus::converged)};
  ContactCertificate within;
  within.method = CertificateMethod::prism_gjk;
  within.independent_gap = -2.4e-5;
  within.disagreement = 1e-6;
  within.tolerance = 2e-6;
  ContactCertificate above = within;
  above.method = CertificateMethod::tessellation_hull;
  above.independent_gap = -1.3e-5;
  above.disagreement = 3e-6;
  ContactCertificate skipped;
  skipped.skipped_reason = "a reason";
  const std::vector<ContactCertificate> certificates{within, above, skipped};
  // Certificates are required exactly when verifying, one per contact.
  EXPECT_THROW(recorder.record_substep({1, 0.125, 2, true, 0}, initial_state(model),
                                       std::vector<NodeReaction>(model.nodes.size()), contacts),
               std::invalid_argument);
  recorder.record_substep({1, 0.125, 2, true, 0}, initial_state(model),
                          std::vector<NodeReaction>(model.nodes.size()), contacts, &certificates);
  recorder.add_verification_time(0.5);
  recorder.finish(converged_result(1, 0.125), nullptr, 0.1);

  const std::vector<std::string> rows = read_lines(dir / "contacts.csv");
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string> first = split_csv(rows[1]);
  ASSERT_EQ(first.size(), 24u);
  EXPECT_DOUBLE_EQ(field_value(first[20]), -2.4e-5);
  EXPECT_DOUBLE_EQ(field_value(first[21]), 1e-6);
  EXPECT_DOUBLE_EQ(field_value(first[22]), 2e-6);
  EXPECT_EQ(first[23], "prism_gjk");
  const std::vector<std::string> last = split_csv(rows[3]);
  ASSERT_EQ(last.size(), 24u);
  EXPECT_EQ(last[20], "");
  EXPECT_EQ(last[23], "skipped");

  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  const nlohmann::json& v = summary.at("verification");
  EXPECT_EQ(v.at("checked").get<long>(), 2);
  EXPECT_EQ(v.at("skipped").get<long>(), 1);
  EXPECT_EQ(v.at("above_tolerance").get<long>(), 1);
  EXPECT_DOUBLE_EQ(v.at("largest_disagreement").get<double>(), 3e-6);
  EXPECT_DOUBLE_EQ(v.at("largest_disagreement_over_tolerance").get<double>(), 1.5);
  EXPECT_EQ(v.at("methods").at("prism_gjk").get<long>(), 1);
  EXPECT_EQ(v.at("methods").at("tessellation_hull").get<long>(), 1);
  EXPECT_EQ(v.at("methods").at("tessellation_bvh").get<long>(), 0);
  EXPECT_EQ(v.at("skipped_reasons").at("a reason").get<long>(), 1);
  EXPECT_DOUBLE_EQ(v.at("time_s").get<double>(), 0.5);
}

TEST(RunRecorder, SummaryHasEveryKeyWithItsType) {
  const Scene scene = make_scene();
  const fs::path dir = fresh_directory("summary");
  RunRecorder recorder(scene, dir, "msms");
  record_three_substeps(recorder, scene.model);
  ContactStatistics statistics;
  for (int s = 0; s < kLocalStatusCount; ++s) statistics.status_counts[s] = 10 * s + 1;
  statistics.active_contacts_max = 2;
  statistics.local_iterations_max = 7;
  statistics.max_penetration = 2e-4;
  statistics.broad_phase_time_s = 0.125;
  statistics.contact_time_s = 0.375;
  recorder.finish(converged_result(3, 0.75), &statistics, 2.5);

  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(summary.at("scene").get<std::string>(), "recorder_fixture");
  EXPECT_EQ(summary.at("formulation").get<std::string>(), "msms");
  EXPECT_TRUE(summary.at("converged").is_boolean());
  EXPECT_TRUE(summary.at("converged").get<bool>());
  EXPECT_EQ(summary.at("substeps").get<int>(), 3);
  EXPECT_EQ(summary.at("bisections").get<int>(), 1);
  EXPECT_EQ(summary.at("newton_iterations").get<int>(), 9);
  EXPECT_DOUBLE_EQ(summary.at("wall_time_s").get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(summary.at("final_time").get<double>(), 0.75);
  EXPECT_TRUE(summary.at("failure").is_string());
  EXPECT_EQ(summary.at("failure").get<std::string>(), "");
  EXPECT_DOUBLE_EQ(summary.at("assembly_time_s").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(summary.at("linear_solve_time_s").get<double>(), 0.25);
  EXPECT_TRUE(summary.at("iterations_per_substep_max").is_number_integer());
  EXPECT_EQ(summary.at("iterations_per_substep_max").get<int>(), 4);
  EXPECT_DOUBLE_EQ(summary.at("iterations_per_substep_mean").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(summary.at("max_penetration").get<double>(), 2e-4);
  EXPECT_EQ(summary.at("active_contacts_max").get<int>(), 2);
  EXPECT_EQ(summary.at("local_iterations_max").get<int>(), 7);
  EXPECT_DOUBLE_EQ(summary.at("contact_time_s").get<double>(), 0.375);
  EXPECT_DOUBLE_EQ(summary.at("broad_phase_time_s").get<double>(), 0.125);
  const nlohmann::json& counts = summary.at("local_status_counts");
  ASSERT_TRUE(counts.is_object());
  EXPECT_EQ(counts.size(), static_cast<std::size_t>(kLocalStatusCount));
  for (int s = 0; s < kLocalStatusCount; ++s) {
    const std::string name(to_string(static_cast<LocalStatus>(s)));
    EXPECT_EQ(counts.at(name).get<long>(), 10 * s + 1) << name;
  }
  EXPECT_EQ(summary.at("nonfinite_values_dropped").get<long>(), 0);
}

TEST(RunRecorder, SummaryWithoutContactHasNullFormulationAndNoContactKeys) {
  const Scene scene = make_scene();
  const fs::path dir = fresh_directory("summary_none");
  RunRecorder recorder(scene, dir, "none");
  SolveResult result;
  result.converged = false;
  result.failure = "sub-step below minimum size at t = 0.5";
  recorder.finish(result, nullptr, 0.5);

  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  EXPECT_TRUE(summary.at("formulation").is_null());
  EXPECT_FALSE(summary.at("converged").get<bool>());
  EXPECT_EQ(summary.at("failure").get<std::string>(), result.failure);
  EXPECT_EQ(summary.at("iterations_per_substep_max").get<int>(), 0);
  for (const char* key : {"max_penetration", "active_contacts_max", "local_iterations_max",
                          "contact_time_s", "broad_phase_time_s", "local_status_counts"}) {
    EXPECT_FALSE(summary.contains(key)) << key;
  }
  EXPECT_FALSE(fs::exists(dir / "contacts.csv"));
  EXPECT_EQ(read_lines(dir / "monitors.csv").size(), 2u);
}

TEST(RunRecorder, NonFiniteValuesAreNotWrittenAndAreCounted) {
  const Scene scene = make_scene(1);
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("nonfinite");
  RunRecorder recorder(scene, dir, "msms");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  recorder.record_iteration({1, 0.5, 1, 1.0, 0.1});
  recorder.record_iteration({1, 0.5, 2, nan, 0.01});  // dropped: 1
  recorder.record_iteration({1, 0.5, 3, 1e-9, 1e-12});

  const ModelState state = initial_state(model);
  std::vector<NodeReaction> reactions(model.nodes.size());
  reactions[0].moment.y() = -inf;  // monitored node "root": monitor row dropped: 1
  const ContactReport good = make_contact(0, -1e-5, LocalStatus::converged);
  ContactReport bad = make_contact(1, nan, LocalStatus::converged);  // dropped: 1
  recorder.record_substep({1, 0.5, 3, true, 0}, state, reactions, {good, bad});

  ModelState broken = initial_state(model);
  broken.position_converged[5].x() = nan;  // unmonitored node: only the VTU is dropped: 1
  recorder.record_substep({2, 1.0, 1, true, 0}, broken,
                          std::vector<NodeReaction>(model.nodes.size()), {});
  recorder.finish(converged_result(2, 1.0), nullptr, nan);  // wall time → null: 1

  EXPECT_EQ(recorder.nonfinite_values_dropped(), 5);
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(summary.at("nonfinite_values_dropped").get<long>(), 5);
  EXPECT_TRUE(summary.at("wall_time_s").is_null());

  const std::vector<std::string> newton = read_lines(dir / "newton.csv");
  ASSERT_EQ(newton.size(), 3u);
  EXPECT_EQ(split_csv(newton[1])[2], "1");
  EXPECT_EQ(split_csv(newton[2])[2], "3");
  const std::vector<std::string> monitors = read_lines(dir / "monitors.csv");
  ASSERT_EQ(monitors.size(), 3u);  // header, time 0, sub-step 2
  EXPECT_DOUBLE_EQ(field_value(split_csv(monitors[2])[0]), 1.0);
  EXPECT_EQ(read_lines(dir / "contacts.csv").size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "vtk" / "step_00001.vtu"));
  EXPECT_FALSE(fs::exists(dir / "vtk" / "step_00002.vtu"));
  EXPECT_EQ(read_text(dir / "results.pvd").find("step_00002"), std::string::npos);

  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    EXPECT_EQ(count_nonfinite_tokens(read_text(entry.path())), 0) << entry.path();
  }
}

TEST(RunRecorder, VtuPointAndCellCountsMatchTheTessellation) {
  const Scene scene = make_scene();
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("vtu_counts");
  RunRecorder recorder(scene, dir, "msms");
  const std::vector<ContactReport> contacts{make_contact(0, -1e-4, LocalStatus::converged),
                                            make_contact(1, -3e-4, LocalStatus::converged)};
  recorder.record_substep({1, 0.5, 2, true, 0}, initial_state(model),
                          std::vector<NodeReaction>(model.nodes.size()), contacts);
  recorder.finish(converged_result(1, 0.5), nullptr, 0.1);

  const long elements = static_cast<long>(model.elements.size());
  const long centerline_points = 5 + 2;
  const long beams = 2;
  const long surface_points = elements * (kPointsZeta + 1) * kPointsTheta;
  const long quads = elements * kPointsZeta * kPointsTheta;

  for (const auto& [file, contact_count] :
       std::vector<std::pair<std::string, long>>{{"step_00000.vtu", 0}, {"step_00001.vtu", 2}}) {
    SCOPED_TRACE(file);
    const std::string xml = read_text(dir / "vtk" / file);
    const long points = surface_points + centerline_points + contact_count;
    const long cells = quads + beams + contact_count;
    EXPECT_EQ(xml_attribute(xml, "NumberOfPoints"), points);
    EXPECT_EQ(xml_attribute(xml, "NumberOfCells"), cells);
    EXPECT_EQ(data_array(xml, "<Points>").size(), static_cast<std::size_t>(3 * points));
    EXPECT_EQ(array_named(xml, "displacement").size(), static_cast<std::size_t>(3 * points));
    EXPECT_EQ(array_named(xml, "contact_force").size(), static_cast<std::size_t>(3 * points));
    EXPECT_EQ(array_named(xml, "gap").size(), static_cast<std::size_t>(points));
    const std::vector<double> beam = array_named(xml, "beam");
    const std::vector<double> kind = array_named(xml, "kind");
    const std::vector<double> types = array_named(xml, "types");
    const std::vector<double> offsets = array_named(xml, "offsets");
    const std::vector<double> connectivity = array_named(xml, "connectivity");
    ASSERT_EQ(beam.size(), static_cast<std::size_t>(cells));
    ASSERT_EQ(kind.size(), static_cast<std::size_t>(cells));
    ASSERT_EQ(types.size(), static_cast<std::size_t>(cells));
    ASSERT_EQ(offsets.size(), static_cast<std::size_t>(cells));
    EXPECT_EQ(offsets.back(), static_cast<double>(connectivity.size()));
    EXPECT_EQ(connectivity.size(),
              static_cast<std::size_t>(4 * quads + centerline_points + contact_count));
    for (double index : connectivity) {
      EXPECT_GE(index, 0.0);
      EXPECT_LT(index, static_cast<double>(points));
    }
    for (long c = 0; c < cells; ++c) {
      const int expected_kind = c < quads ? 0 : (c < quads + beams ? 1 : 2);
      const int expected_type = c < quads ? 9 : (c < quads + beams ? 4 : 1);
      EXPECT_EQ(kind[c], expected_kind) << c;
      EXPECT_EQ(types[c], expected_type) << c;
    }
    EXPECT_EQ(beam[0], 0.0);
    EXPECT_EQ(beam[quads - 1], 1.0);  // the last element belongs to "upper"
    EXPECT_EQ(beam[quads], 0.0);
    EXPECT_EQ(beam[quads + 1], 1.0);
    if (contact_count > 0) {
      const std::vector<double> gap = array_named(xml, "gap");
      const std::vector<double> force = array_named(xml, "contact_force");
      EXPECT_DOUBLE_EQ(gap[points - 1], -3e-4);
      EXPECT_DOUBLE_EQ(force[3 * (points - 1) + 2], -300.0);
      EXPECT_EQ(force[3 * (points - 3) + 2], 0.0);  // last centerline point
      const Vec3 contact_point = point_at(data_array(xml, "<Points>"), points - 1);
      EXPECT_TRUE(contact_point.isApprox(contacts[1].point_a, 1e-12));
    }
  }
}

TEST(RunRecorder, UndeformedEllipticSurfaceLiesAtTheSemiAxesFromTheCenterline) {
  const Scene scene = make_scene();
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("vtu_surface");
  RunRecorder recorder(scene, dir, "none");
  recorder.finish(converged_result(0, 0.0), nullptr, 0.1);

  const std::string xml = read_text(dir / "vtk" / "step_00000.vtu");
  const std::vector<double> xyz = data_array(xml, "<Points>");
  const std::vector<double> connectivity = array_named(xml, "connectivity");
  const std::vector<double> displacement = array_named(xml, "displacement");
  for (double d : displacement) EXPECT_EQ(d, 0.0);

  const int stations = kPointsZeta + 1;
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    const Element& element = model.elements[e];
    const Node& node_a = model.nodes[element.nodes[0]];
    const Node& node_b = model.nodes[element.nodes[1]];
    const Mat3& rotation = node_a.reference_rotation;  // same at both ends of a straight beam
    for (int j = 0; j < stations; ++j) {
      const double zeta = -1.0 + 2.0 * j / kPointsZeta;
      const Vec3 center = 0.5 * (1.0 - zeta) * node_a.reference_position +
                          0.5 * (1.0 + zeta) * node_b.reference_position;
      for (int i = 0; i < kPointsTheta; ++i) {
        const long index = (static_cast<long>(e) * stations + j) * kPointsTheta + i;
        const Vec3 local = rotation.transpose() * (point_at(xyz, index) - center);
        EXPECT_NEAR(local.z(), 0.0, 1e-9);
        const double ellipse =
            std::pow(local.x() / kSemiAxisA, 2) + std::pow(local.y() / kSemiAxisB, 2);
        EXPECT_NEAR(ellipse, 1.0, 1e-8) << e << ' ' << j << ' ' << i;
        const double distance = local.norm();
        if (i == 0 || i == kPointsTheta / 2) {
          EXPECT_NEAR(distance, kSemiAxisA, 1e-9);
        }
        if (i == kPointsTheta / 4 || i == 3 * kPointsTheta / 4) {
          EXPECT_NEAR(distance, kSemiAxisB, 1e-9);
        }
        const double theta = 2.0 * std::numbers::pi * i / kPointsTheta;
        EXPECT_GT(local.x() * std::cos(theta) + local.y() * std::sin(theta),
                  0.0);  // θ counter-clockwise
      }
    }
  }

  // Every quad's right-hand normal points away from the centerline of its element.
  const long quads = static_cast<long>(model.elements.size()) * kPointsZeta * kPointsTheta;
  for (long q = 0; q < quads; ++q) {
    const long element = q / (kPointsZeta * kPointsTheta);
    const Node& node_a = model.nodes[model.elements[element].nodes[0]];
    const Node& node_b = model.nodes[model.elements[element].nodes[1]];
    const Vec3 p0 = point_at(xyz, static_cast<long>(connectivity[4 * q]));
    const Vec3 p1 = point_at(xyz, static_cast<long>(connectivity[4 * q + 1]));
    const Vec3 p3 = point_at(xyz, static_cast<long>(connectivity[4 * q + 3]));
    const Vec3 axis = (node_b.reference_position - node_a.reference_position).normalized();
    Vec3 radial = p0 - node_a.reference_position;
    radial -= radial.dot(axis) * axis;
    EXPECT_GT((p1 - p0).cross(p3 - p0).dot(radial), 0.0) << q;
  }
}

TEST(RunRecorder, VtuFollowsTranslationAndRotationOfTheNodes) {
  const Scene scene = make_scene(1);
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("vtu_motion");
  RunRecorder recorder(scene, dir, "none");

  ModelState state = initial_state(model);
  const Vec3 shift(0.25, -0.5, 2.0);
  for (Vec3& x : state.position_converged) x += shift;
  // Turn the end B (node 6) of "upper" by 90° about the beam axis (global y): its local
  // e1 goes from +z to +x, while end A keeps e1 = +z.
  const Mat3 turn = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()).toRotationMatrix();
  state.rotation_converged[6] = turn * state.rotation_converged[6];
  recorder.record_substep({1, 1.0, 2, true, 0}, state,
                          std::vector<NodeReaction>(model.nodes.size()), {});
  recorder.finish(converged_result(1, 1.0), nullptr, 0.1);

  const std::string xml = read_text(dir / "vtk" / "step_00001.vtu");
  const std::vector<double> xyz = data_array(xml, "<Points>");
  const std::vector<double> displacement = array_named(xml, "displacement");
  const long lower_surface = 2L * (kPointsZeta + 1) * kPointsTheta;
  for (long p = 0; p < lower_surface; ++p) {
    EXPECT_TRUE(point_at(displacement, p).isApprox(shift, 1e-9)) << p;
  }
  const long centerline_begin = 3L * (kPointsZeta + 1) * kPointsTheta;
  for (long p = centerline_begin; p < centerline_begin + 7; ++p) {
    EXPECT_TRUE(point_at(displacement, p).isApprox(shift, 1e-9)) << p;
  }
  // θ = 0 points of "upper" at each station ζ_j: x(ζ) + a (N1 Q_A + N2 Q_B) e1, with
  // Q_A e1 = z and Q_B e1 = x: the rotation tensors are interpolated (docs/formulation.md
  // (3.6)), so between the ends the point is not at distance a from the centerline.
  for (int j = 0; j <= kPointsZeta; ++j) {
    const double zeta = -1.0 + 2.0 * j / kPointsZeta;
    const double n1 = 0.5 * (1.0 - zeta);
    const double n2 = 0.5 * (1.0 + zeta);
    const Vec3 center = Vec3(1.0, zeta, 0.5) + shift;
    const Vec3 expected = center + kSemiAxisA * (n1 * Vec3::UnitZ() + n2 * Vec3::UnitX());
    const long index = lower_surface + static_cast<long>(j) * kPointsTheta;
    EXPECT_TRUE(point_at(xyz, index).isApprox(expected, 1e-9))
        << j << ": " << point_at(xyz, index).transpose();
    const Vec3 reference = Vec3(1.0, zeta, 0.5 + kSemiAxisA);
    EXPECT_TRUE(point_at(displacement, index).isApprox(expected - reference, 1e-9)) << j;
  }
}

TEST(RunRecorder, VtkIntervalThinsSmallSubstepsAndKeepsTheLast) {
  Scene scene = make_scene(1);
  scene.output.vtk_interval = 0.25;
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("vtk_interval");
  RunRecorder recorder(scene, dir, "none");
  const ModelState state = initial_state(model);
  const std::vector<NodeReaction> reactions(model.nodes.size());
  // Sub-steps of 0.1: written at t = 0 (reference), 0.3, 0.6, 0.9 and the last, 1.0.
  for (int s = 1; s <= 10; ++s) {
    recorder.record_substep({s, 0.1 * s, 1, true, 0}, state, reactions, {});
  }
  recorder.finish(converged_result(10, 1.0), nullptr, 0.1);
  for (int s = 0; s <= 10; ++s) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%05d.vtu", s);
    const bool expected = s == 0 || s == 3 || s == 6 || s == 9 || s == 10;
    EXPECT_EQ(fs::exists(dir / "vtk" / name), expected) << name;
  }
}

TEST(RunRecorder, WritesEveryKthStepTheFirstAndTheLastAndLeavesNoTemporaries) {
  const Scene scene = make_scene(2);
  const Model& model = scene.model;
  const fs::path dir = fresh_directory("pvd");
  RunRecorder recorder(scene, dir, "msms");
  const ModelState state = initial_state(model);
  const std::vector<NodeReaction> reactions(model.nodes.size());
  for (int s = 1; s <= 5; ++s) {
    recorder.record_substep({s, 0.2 * s, 1, true, 0}, state, reactions, {});
    if (s == 3) {
      const std::string pvd = read_text(dir / "results.pvd");
      EXPECT_NE(pvd.find("file=\"vtk/step_00002.vtu\""), std::string::npos);
      EXPECT_EQ(pvd.find("step_00003"), std::string::npos);
    }
  }
  EXPECT_FALSE(fs::exists(dir / "vtk" / "step_00005.vtu"));  // the last waits for finish
  recorder.finish(converged_result(5, 1.0), nullptr, 0.1);

  for (const char* name :
       {"step_00000.vtu", "step_00002.vtu", "step_00004.vtu", "step_00005.vtu"}) {
    EXPECT_TRUE(fs::exists(dir / "vtk" / name)) << name;
  }
  for (const char* name : {"step_00001.vtu", "step_00003.vtu"}) {
    EXPECT_FALSE(fs::exists(dir / "vtk" / name)) << name;
  }
  const std::string pvd = read_text(dir / "results.pvd");
  std::size_t datasets = 0;
  for (std::size_t at = pvd.find("<DataSet"); at != std::string::npos;
       at = pvd.find("<DataSet", at + 1)) {
    ++datasets;
  }
  EXPECT_EQ(datasets, 4u);
  EXPECT_NE(pvd.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"vtk/step_00000.vtu\"/>"),
            std::string::npos);
  EXPECT_NE(pvd.find("<DataSet timestep=\"1\" group=\"\" part=\"0\" file=\"vtk/step_00005.vtu\"/>"),
            std::string::npos);
  EXPECT_TRUE(files_ending_with(dir, ".tmp").empty());
  for (const char* name :
       {"summary.json", "newton.csv", "steps.csv", "monitors.csv", "contacts.csv"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
}

TEST(RunRecorder, WithoutVtkWritesNoVtkFiles) {
  Scene scene = make_scene();
  scene.output.vtk = false;
  const fs::path dir = fresh_directory("no_vtk");
  RunRecorder recorder(scene, dir, "none");
  recorder.record_substep({1, 1.0, 1, true, 0}, initial_state(scene.model),
                          std::vector<NodeReaction>(scene.model.nodes.size()), {});
  recorder.finish(converged_result(1, 1.0), nullptr, 0.1);
  EXPECT_FALSE(fs::exists(dir / "vtk"));
  EXPECT_FALSE(fs::exists(dir / "results.pvd"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
}

TEST(RunRecorder, RejectsMisuse) {
  Scene bad_output = make_scene();
  bad_output.output.vtk_every = 0;
  EXPECT_THROW(RunRecorder(bad_output, fresh_directory("misuse_every"), "none"),
               std::invalid_argument);

  const Scene scene = make_scene();
  RunRecorder recorder(scene, fresh_directory("misuse"), "msms");
  const ModelState state = initial_state(scene.model);
  EXPECT_THROW(
      recorder.record_substep({1, 1.0, 1, true, 0}, state, std::vector<NodeReaction>(3), {}),
      std::invalid_argument);
  ContactReport unknown_beam = make_contact(0, 0.0, LocalStatus::converged);
  unknown_beam.beam_b = 2;
  EXPECT_THROW(
      recorder.record_substep({1, 1.0, 1, true, 0}, state,
                              std::vector<NodeReaction>(scene.model.nodes.size()), {unknown_beam}),
      std::invalid_argument);
  recorder.finish(converged_result(0, 0.0), nullptr, 0.1);
  EXPECT_THROW(recorder.record_iteration({1, 1.0, 1, 0.0, 0.0}), std::logic_error);
  EXPECT_THROW(recorder.finish(converged_result(0, 0.0), nullptr, 0.1), std::logic_error);
}

// ---------------------------------------------------------------------------
// NaN/Inf injected into the solve (beams/static_solver.hpp): a force contribution
// that puts a NaN into the residual or the tangent of chosen sub-step attempts.

enum class Poison { residual, tangent };

class NanInjection : public ForceContribution {
 public:
  /// Poisons every evaluation of attempts first_attempt..last_attempt (1-based).
  NanInjection(Poison where, int first_attempt, int last_attempt)
      : where_(where), first_(first_attempt), last_(last_attempt) {}

  void begin_substep(const Model&, const ModelState&) override { ++attempt_; }
  bool assemble(const Model& model, const ModelState&, SystemAssembly& assembly) override {
    if (attempt_ < first_ || attempt_ > last_) return true;
    ++poisoned_;
    const int tip = kDofsPerNode * (static_cast<int>(model.nodes.size()) - 1);
    const std::array<int, 1> dof{tip + 2};
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Eigen::VectorXd r(1);
    Eigen::MatrixXd k(1, 1);
    r << (where_ == Poison::residual ? nan : 0.0);
    k << (where_ == Poison::tangent ? nan : 0.0);
    assembly.add(dof, r, k);
    return true;
  }
  void commit(const Model&, const ModelState&) override {}
  void rollback() override {}

  int attempts() const { return attempt_; }
  int poisoned() const { return poisoned_; }

 private:
  Poison where_;
  int first_, last_;
  int attempt_ = 0;
  int poisoned_ = 0;
};

struct InjectedRun {
  SolveResult result;
  double tip_uz = 0.0;
  nlohmann::json summary;
  fs::path dir;
};

/// The tip-loaded cantilever (validation scene, one sub-step, adaptive) solved with
/// `contribution` and recorded as `beamcontact run` records it.
InjectedRun run_cantilever(ForceContribution* contribution, const std::string& name) {
  Scene scene = read_scene(scene_path("validation/cantilever_tip_load.toml"));
  InjectedRun run;
  run.dir = fresh_directory(name);
  RunRecorder recorder(scene, run.dir, "none");
  SolveObserver observer;
  observer.on_iteration = [&](const NewtonRecord& record) { recorder.record_iteration(record); };
  observer.on_substep = [&](const SubstepRecord& record, const ModelState& state,
                            const std::vector<NodeReaction>& reactions) {
    recorder.record_substep(record, state, reactions, {});
  };
  ModelState state = initial_state(scene.model);
  run.result = solve_static(scene.model, state, contribution, observer);
  recorder.finish(run.result, nullptr, 0.5);
  EXPECT_EQ(recorder.nonfinite_values_dropped(), 0);
  const int tip = static_cast<int>(scene.model.nodes.size()) - 1;
  run.tip_uz = total_displacement(scene.model, state, tip).z();
  run.summary = nlohmann::json::parse(read_text(run.dir / "summary.json"));
  return run;
}

void expect_no_nonfinite_in_any_file(const fs::path& dir) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    EXPECT_EQ(count_nonfinite_tokens(read_text(entry.path())), 0) << entry.path();
  }
  EXPECT_EQ(files, 4);  // summary.json, newton.csv, steps.csv, monitors.csv (vtk = false)
}

TEST(NonFiniteInjection, NanInTheResidualOfOneAttemptIsBisectedAndReported) {
  const InjectedRun clean = run_cantilever(nullptr, "inject_clean");
  ASSERT_TRUE(clean.result.converged);
  EXPECT_EQ(clean.result.bisections, 0);
  EXPECT_EQ(clean.result.nonfinite_attempts, 0);
  EXPECT_EQ(clean.summary.at("nonfinite_attempts").get<int>(), 0);

  // The whole step in one sub-step is attempt 1: poisoned. Its halves converge.
  NanInjection injection(Poison::residual, 1, 1);
  const InjectedRun run = run_cantilever(&injection, "inject_residual");
  EXPECT_EQ(injection.poisoned(), 1);  // detected at the first evaluation
  ASSERT_TRUE(run.result.converged) << run.result.failure;
  EXPECT_EQ(run.result.bisections, 1);
  EXPECT_EQ(run.result.nonfinite_attempts, 1);
  EXPECT_EQ(run.result.substeps, 2);
  EXPECT_EQ(injection.attempts(), 3);
  // The same answer as without the NaN: -1.023557270e-4 m (scene comment).
  EXPECT_NEAR(run.tip_uz, clean.tip_uz, 1e-12);
  EXPECT_NEAR(run.tip_uz, -1.0235e-4, 1e-7);
  EXPECT_EQ(run.summary.at("nonfinite_attempts").get<int>(), 1);
  EXPECT_EQ(run.summary.at("bisections").get<int>(), 1);
  EXPECT_TRUE(run.summary.at("converged").get<bool>());
  EXPECT_EQ(run.summary.at("nonfinite_values_dropped").get<long>(), 0);
  const std::vector<std::string> steps = read_lines(run.dir / "steps.csv");
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(split_csv(steps[1])[4], "1");  // the first sub-step needed one bisection
  expect_no_nonfinite_in_any_file(run.dir);
}

TEST(NonFiniteInjection, NanInTheTangentIsBisectedAndReported) {
  // Attempts 1 and 2 (the whole step, then its first half) are poisoned: two bisections.
  NanInjection injection(Poison::tangent, 1, 2);
  const InjectedRun run = run_cantilever(&injection, "inject_tangent");
  ASSERT_TRUE(run.result.converged) << run.result.failure;
  EXPECT_EQ(run.result.bisections, 2);
  EXPECT_EQ(run.result.nonfinite_attempts, 2);
  EXPECT_NEAR(run.tip_uz, -1.0235e-4, 1e-7);
  EXPECT_EQ(run.summary.at("nonfinite_attempts").get<int>(), 2);
  expect_no_nonfinite_in_any_file(run.dir);
}

TEST(NonFiniteInjection, PersistentNanStopsAfterTheBisectionsWithTheReason) {
  NanInjection injection(Poison::tangent, 1, 1000);
  const InjectedRun run = run_cantilever(&injection, "inject_always");
  EXPECT_FALSE(run.result.converged);
  // max_bisections = 10 (default): the attempt and its 10 bisections all fail.
  EXPECT_EQ(run.result.bisections, 10);
  EXPECT_EQ(run.result.nonfinite_attempts, 11);
  EXPECT_EQ(run.result.substeps, 0);
  EXPECT_NE(run.result.failure.find("non-finite tangent"), std::string::npos) << run.result.failure;
  EXPECT_NE(run.result.failure.find("after 10 bisections"), std::string::npos);
  EXPECT_FALSE(run.summary.at("converged").get<bool>());
  EXPECT_EQ(run.summary.at("nonfinite_attempts").get<int>(), 11);
  EXPECT_EQ(run.summary.at("failure").get<std::string>(), run.result.failure);
  expect_no_nonfinite_in_any_file(run.dir);
}

}  // namespace
}  // namespace bc
