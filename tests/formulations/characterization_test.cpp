// Characterization of every formulation on the characterization scenes: the table of
// benchmarks/characterization/support_matrix.toml (formulation × scene → accurate with a
// tolerance / reported / fails because of a status) is run and asserted here, and the
// same table, rendered, must be the one README.md shows.
#include <gtest/gtest.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "beams/model_state.hpp"
#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_factory.hpp"
#include "formulations/registry.hpp"
#include "tests/support/crossing_closed_form.hpp"
#include "tests/test_support.hpp"

namespace bc {
namespace {

namespace fs = std::filesystem;

const fs::path kMatrix =
    fs::path(BEAMCONTACT_SOURCE_DIR) / "benchmarks" / "characterization" / "support_matrix.toml";

struct SceneEntry {
  std::string name, file, measure, title;
};

struct Expectation {
  std::string formulation, scene, result, because, note;
  double tolerance = 0.0;
  FormulationTable settings;
};

struct Matrix {
  std::vector<SceneEntry> scenes;
  std::vector<Expectation> expectations;
};

Matrix read_matrix() {
  const toml::table root = toml::parse_file(kMatrix.string());
  Matrix matrix;
  for (const toml::node& node : *root["scene"].as_array()) {
    const toml::table& t = *node.as_table();
    matrix.scenes.push_back({t["name"].value_or(""), t["file"].value_or(""),
                             t["measure"].value_or(""), t["title"].value_or("")});
  }
  for (const toml::node& node : *root["expect"].as_array()) {
    const toml::table& t = *node.as_table();
    Expectation e;
    e.formulation = t["formulation"].value_or("");
    e.scene = t["scene"].value_or("");
    e.result = t["result"].value_or("");
    e.because = t["because"].value_or("");
    e.note = t["note"].value_or("");
    e.tolerance = t["tolerance"].value_or(0.0);
    if (const toml::table* settings = t["settings"].as_table()) {
      for (auto&& [key, value] : *settings) {
        SettingValue setting;
        if (value.is_integer()) {
          setting.value = static_cast<long long>(value.as_integer()->get());
        } else if (value.is_floating_point()) {
          setting.value = value.as_floating_point()->get();
        } else if (value.is_boolean()) {
          setting.value = value.as_boolean()->get();
        } else {
          setting.value = value.as_string()->get();
        }
        e.settings[std::string(key.str())] = setting;
      }
    }
    matrix.expectations.push_back(e);
  }
  return matrix;
}

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%g %%", 100.0 * fraction);
  return text;
}

// The README block: one row per registered formulation, one column per scene.
std::string render(const Matrix& matrix) {
  std::ostringstream out;
  out << "| formulation |";
  for (const SceneEntry& scene : matrix.scenes) out << ' ' << scene.title << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < matrix.scenes.size(); ++i) out << "---|";
  out << '\n';
  for (const FormulationEntry& entry : formulation_registry()) {
    out << "| `" << entry.name << "` |";
    for (const SceneEntry& scene : matrix.scenes) {
      std::string cell = "not characterized";
      for (const Expectation& e : matrix.expectations) {
        if (e.formulation != entry.name || e.scene != scene.name) continue;
        if (e.result == "accurate") cell = "≤ " + percent(e.tolerance);
        if (e.result == "reported") cell = "runs (not asserted)";
        if (e.result == "fails") cell = "fails: " + e.because;
        if (!e.note.empty()) cell += "; " + e.note;
      }
      out << ' ' << cell << " |";
    }
    out << '\n';
  }
  return out.str();
}

struct Measured {
  SolveResult solve;
  ContactStatistics statistics;
  std::vector<ContactReport> reports;  ///< of the last converged sub-step
  std::vector<double> errors;          ///< the measure's errors (relative)
  std::string text;                    ///< what was measured, for messages
};

Measured run(const SceneEntry& entry, const Expectation& expectation) {
  Scene scene = read_scene(scene_path(entry.file));
  scene.contact.formulation = expectation.formulation;
  for (const auto& [key, value] : expectation.settings) {
    scene.contact.tables[expectation.formulation][key] = value;
  }
  check_contact_settings(scene.model, scene.contact);
  const auto contact = make_contact_formulation(scene.model, scene.contact);
  Measured measured;
  SolveObserver observer;
  observer.on_substep = [&](const SubstepRecord&, const ModelState&,
                            const std::vector<NodeReaction>&) {
    measured.reports = contact->reports();
  };
  ModelState state = initial_state(scene.model);
  measured.solve = solve_static(scene.model, state, contact.get(), observer);
  measured.statistics = contact->statistics();
  Vec3 on_a = Vec3::Zero();
  for (const ContactReport& report : measured.reports) on_a += report.force_on_a;
  std::ostringstream text;
  if (entry.measure == "crossing_force") {
    const double expected = test_support::analytic_force(test_support::crossing_geometry(scene));
    measured.errors.push_back(std::abs(on_a.norm() - expected) / expected);
    text << "force " << on_a.norm() << " N against the rigid limit " << expected << " N";
  } else if (entry.measure == "line_load") {
    double applied = 0.0;
    for (const NodalLoad& load : scene.model.steps.front().loads) applied += -load.force.z();
    measured.errors.push_back(std::abs(-on_a.z() - applied) / applied);
    // Force carried per element of the lower beam against the uniform share.
    std::map<int, double> per_element;
    for (const ContactReport& report : measured.reports) {
      per_element[report.element_a] += -report.force_on_a.z();
    }
    const int elements = static_cast<int>(scene.model.beams.front().elements.size());
    double worst = per_element.size() == static_cast<std::size_t>(elements) ? 0.0 : 1.0;
    for (const auto& [element, force] : per_element) {
      worst = std::max(worst, std::abs(force - applied / elements) / (applied / elements));
    }
    measured.errors.push_back(worst);
    text << "resultant " << -on_a.z() << " N of " << applied << " N; per element within "
         << percent(worst) << " of the uniform share (" << per_element.size() << " of " << elements
         << " elements carry load)";
  }
  measured.text = text.str();
  return measured;
}

TEST(CharacterizationTest, EveryFormulationBehavesAsTheSupportMatrixSays) {
  const Matrix matrix = read_matrix();
  for (const Expectation& e : matrix.expectations) {
    SCOPED_TRACE(e.formulation + " on " + e.scene);
    ASSERT_NE(find_formulation(e.formulation), nullptr) << "not registered";
    const SceneEntry* entry = nullptr;
    for (const SceneEntry& scene : matrix.scenes) {
      if (scene.name == e.scene) entry = &scene;
    }
    ASSERT_NE(entry, nullptr) << "unknown scene";
    const Measured measured = run(*entry, e);
    if (e.result == "fails") {
      EXPECT_FALSE(measured.solve.converged) << measured.text;
      const auto status = std::find_if(std::begin(kAllLocalStatuses), std::end(kAllLocalStatuses),
                                       [&](LocalStatus s) { return to_string(s) == e.because; });
      ASSERT_NE(status, std::end(kAllLocalStatuses)) << "unknown status " << e.because;
      EXPECT_GT(measured.statistics.status_counts[static_cast<int>(*status)] +
                    measured.statistics.rejected_status_counts[static_cast<int>(*status)],
                0)
          << "no local problem ended " << e.because;
      continue;
    }
    ASSERT_TRUE(measured.solve.converged) << measured.solve.failure;
    RecordProperty(e.formulation + "." + e.scene, measured.text);
    if (e.result == "accurate") {
      for (const double error : measured.errors) {
        EXPECT_LE(error, e.tolerance) << measured.text;
      }
    }
  }
}

TEST(CharacterizationTest, EveryRegisteredFormulationIsCharacterizedOnEveryScene) {
  const Matrix matrix = read_matrix();
  for (const FormulationEntry& entry : formulation_registry()) {
    for (const SceneEntry& scene : matrix.scenes) {
      int count = 0;
      for (const Expectation& e : matrix.expectations) {
        count += e.formulation == entry.name && e.scene == scene.name ? 1 : 0;
      }
      EXPECT_EQ(count, 1) << entry.name << " on " << scene.name;
    }
  }
}

TEST(CharacterizationTest, TheReadmeShowsTheSupportMatrix) {
  const std::string readme = read_text(fs::path(BEAMCONTACT_SOURCE_DIR) / "README.md");
  const std::string begin = "<!-- characterization:begin -->\n";
  const std::size_t from = readme.find(begin);
  const std::size_t to = readme.find("<!-- characterization:end -->");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  const std::string expected = render(read_matrix());
  EXPECT_EQ(readme.substr(from + begin.size(), to - from - begin.size()), expected)
      << "README.md's characterization block should be:\n"
      << expected;
}

}  // namespace
}  // namespace bc
