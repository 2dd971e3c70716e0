// Scene reader of benchmarks/harness/scene.hpp: TOML text → validated Scene.
//
// The format is documented in benchmarks/scenes/README.md. Reading goes in
// this order, so that names are known before they are referenced:
//   1. syntax (toml++), unknown top-level tables
//   2. [scene], [limits], [solver], [[material]], [[section]]
//   3. [[beam]] (meshed with add_straight_beam / add_arc_beam)
//   4. [[support]], [[monitor]] (node references "BEAM.start|end|<index>")
//   5. [[step]] with its motions, waves and loads (DOF conflict checks)
//   6. [contact], [output]
// Every failure throws SceneError(file, key, message) with key the TOML path of
// the offending value ("beam[1].elements", "step[0].motion[2].node").
#include "benchmarks/harness/scene.hpp"

#include "benchmarks/harness/toml_reader_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "formulations/contact_factory.hpp"
#include "formulations/registry.hpp"

namespace bc {

namespace {

std::string compose_what(const std::string& file, const std::string& key,
                         const std::string& message) {
  std::string text = file.empty() ? std::string("<scene>") : file;
  text += ": ";
  if (!key.empty()) text += key + ": ";
  return text + message;
}

}  // namespace

SceneError::SceneError(const std::string& file, const std::string& key, const std::string& message)
    : std::runtime_error(compose_what(file, key, message)),
      file_(file),
      key_(key),
      message_(message) {}

namespace {

constexpr std::array<std::string_view, 6> kDofNames{"ux", "uy", "uz", "rx", "ry", "rz"};

using namespace toml_input;

/// Everything the reader needs to resolve names while building the model.
struct SceneBuilder {
  std::string file;
  Scene scene;
  std::map<std::string, int> material_index, section_index, beam_index;
  std::vector<std::string> node_labels;  ///< "BEAM.k" for every global node
  /// Per node and DOF: index of the support holding it, −1 if free.
  std::vector<std::array<int, 6>> support_of;
  /// Overrides applied while building (SceneOverrides::refine, ::substeps).
  const SceneOverrides::Factor* refine = nullptr;
  const SceneOverrides::Factor* substeps = nullptr;

  void read(const toml::table& root);

 private:
  void read_scene_table(const TableReader& root);
  void read_limits(const TableReader& root);
  void read_solver(const TableReader& root);
  void read_materials(const TableReader& root);
  void read_sections(const TableReader& root);
  void read_beams(const TableReader& root);
  void read_supports(const TableReader& root);
  void read_monitors(const TableReader& root);
  void read_references(const TableReader& root);
  void read_steps(const TableReader& root);
  void read_contact(const TableReader& root);
  void read_output(const TableReader& root);

  int resolve_node(const TableReader& table, std::string_view key) const;
  /// SceneError for a count above its [limits] entry, attributed to the override
  /// (refine, substeps factor) when one made it so.
  [[noreturn]] void fail_limit(const TableReader& table, std::string_view key, long long value,
                               long long total, long long limit, const std::string& what,
                               const std::string& limit_key,
                               const SceneOverrides::Factor* factor) const;
  /// value × override.factor, or SceneError attributed to the override above `limit`.
  int multiplied(const TableReader& table, std::string_view key, int value,
                 const SceneOverrides::Factor& factor, long long limit) const;
  std::string unique_name(const TableReader& table, std::set<std::string>& seen,
                          std::string_view kind) const;
};

void SceneBuilder::read(const toml::table& root_table) {
  const TableReader root(file, root_table, "",
                         {"scene", "solver", "material", "section", "beam", "support", "monitor",
                          "step", "contact", "output", "reference", "limits"});
  read_scene_table(root);
  read_limits(root);
  read_solver(root);
  read_materials(root);
  read_sections(root);
  read_beams(root);
  read_supports(root);
  read_monitors(root);
  read_references(root);
  read_steps(root);
  read_contact(root);
  read_output(root);
}

std::string SceneBuilder::unique_name(const TableReader& table, std::set<std::string>& seen,
                                      std::string_view kind) const {
  const std::string name = table.required_string("name");
  if (name.empty()) table.fail("name", "expected a non-empty " + std::string(kind) + " name");
  if (!seen.insert(name).second) {
    table.fail("name", "duplicate " + std::string(kind) + " name " + in_quotes(name) +
                           ": names must be unique");
  }
  return name;
}

void SceneBuilder::read_scene_table(const TableReader& root) {
  std::string stem = std::filesystem::path(file).stem().string();
  scene.name = stem;
  const toml::table* table = root.table("scene");
  if (table == nullptr) {
    if (stem.empty())
      root.fail("scene", "missing [scene] table with a name (and no file name to default to)");
    return;
  }
  const TableReader reader(file, *table, "scene", {"name", "description"});
  if (const std::optional<std::string> name = reader.string("name")) {
    if (name->empty()) reader.fail("name", "expected a non-empty scene name");
    scene.name = *name;
  } else if (stem.empty()) {
    reader.fail_missing("name", "a string; no file name to default to");
  }
  scene.description = reader.string("description").value_or("");
}

void SceneBuilder::read_limits(const TableReader& root) {
  const toml::table* table = root.table("limits");
  if (table == nullptr) return;
  const TableReader reader(file, *table, "limits",
                           {"max_elements", "max_substeps", "max_output_mb"});
  SceneLimits& limits = scene.limits;
  const auto read = [&](std::string_view key, long long& value) {
    if (const std::optional<long long> given = reader.integer(key)) {
      if (*given < 1 || *given > SceneLimits::kCeiling) {
        reader.fail(key, "expected an integer in [1, " + std::to_string(SceneLimits::kCeiling) +
                             "], found " + std::to_string(*given));
      }
      value = *given;
    }
  };
  read("max_elements", limits.max_elements);
  read("max_substeps", limits.max_substeps);
  read("max_output_mb", limits.max_output_mb);
}

void SceneBuilder::read_solver(const TableReader& root) {
  const toml::table* table = root.table("solver");
  if (table == nullptr) return;
  const TableReader reader(file, *table, "solver",
                           {"convergence", "paper_tolerance", "residual_tolerance",
                            "relative_tolerance", "increment_tolerance", "max_iterations",
                            "easy_iterations", "line_search", "ordering", "supernodal_above"});
  SolverSettings& solver = scene.model.solver;
  if (const std::optional<std::string> test = reader.string("convergence")) {
    if (*test == "strict") {
      solver.convergence = ConvergenceTest::strict;
    } else if (*test == "paper") {
      solver.convergence = ConvergenceTest::paper;
    } else {
      reader.fail("convergence", "expected \"strict\" or \"paper\", found \"" + *test + "\"");
    }
  }
  solver.paper_tolerance = reader.number("paper_tolerance").value_or(solver.paper_tolerance);
  reader.require("paper_tolerance", solver.paper_tolerance > 0.0 && solver.paper_tolerance < 1.0,
                 "a number in (0, 1)", solver.paper_tolerance);
  solver.residual_tolerance =
      reader.number("residual_tolerance").value_or(solver.residual_tolerance);
  reader.require("residual_tolerance", solver.residual_tolerance > 0.0, "a number > 0",
                 solver.residual_tolerance);
  solver.relative_tolerance =
      reader.number("relative_tolerance").value_or(solver.relative_tolerance);
  reader.require("relative_tolerance", solver.relative_tolerance >= 0.0, "a number ≥ 0",
                 solver.relative_tolerance);
  solver.increment_tolerance =
      reader.number("increment_tolerance").value_or(solver.increment_tolerance);
  reader.require("increment_tolerance", solver.increment_tolerance > 0.0, "a number > 0",
                 solver.increment_tolerance);
  solver.max_iterations = reader.bounded_integer("max_iterations", solver.max_iterations, 1, 10000);
  solver.easy_iterations =
      reader.bounded_integer("easy_iterations", solver.easy_iterations, 0, 10000);
  solver.line_search = reader.boolean("line_search", solver.line_search);
  if (const std::optional<std::string> ordering = reader.string("ordering")) {
    const std::optional<LinearOrdering> chosen = linear_ordering_from_name(*ordering);
    if (!chosen) {
      reader.fail("ordering", "expected \"auto\", \"amd\", \"metis\" or \"nesdis\", found \"" +
                                  *ordering + "\"");
    }
    solver.linear.ordering = *chosen;
  }
  solver.linear.supernodal_above = reader.bounded_integer(
      "supernodal_above", solver.linear.supernodal_above, 0, SceneLimits::kCeiling);
}

void SceneBuilder::read_materials(const TableReader& root) {
  std::set<std::string> seen;
  const std::vector<const toml::table*> tables = root.tables("material");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const TableReader reader(file, *tables[i], indexed("material", i), {"name", "E", "nu"});
    Material material;
    material.name = unique_name(reader, seen, "material");
    material.youngs_modulus = reader.required_number("E");
    reader.require("E", material.youngs_modulus > 0.0, "Young's modulus E > 0",
                   material.youngs_modulus);
    material.poisson_ratio = reader.required_number("nu");
    reader.require("nu", material.poisson_ratio > -1.0 && material.poisson_ratio < 0.5,
                   "Poisson's ratio nu in (-1, 0.5)", material.poisson_ratio);
    material_index[material.name] = static_cast<int>(scene.model.materials.size());
    scene.model.materials.push_back(material);
  }
}

void SceneBuilder::read_sections(const TableReader& root) {
  std::set<std::string> seen;
  const std::vector<const toml::table*> tables = root.tables("section");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const TableReader reader(file, *tables[i], indexed("section", i),
                             {"name", "a", "b", "n", "shear_factor", "area", "inertia_1",
                              "inertia_2", "torsion_constant"});
    const std::string name = unique_name(reader, seen, "section");
    const double a = reader.required_number("a");
    reader.require("a", a > 0.0, "semi-axis a > 0", a);
    const double b = reader.required_number("b");
    reader.require("b", b > 0.0, "semi-axis b > 0", b);
    const double n = reader.required_number("n");
    reader.require("n", n >= 2.0, "exponent n ≥ 2", n);
    const double shear_factor = reader.number("shear_factor").value_or(1.0);
    reader.require("shear_factor", shear_factor > 0.0, "shear_factor > 0", shear_factor);
    SuperellipseSection section(a, b, n, shear_factor);
    // Optional explicit stiffness constants (the contact surface stays the superellipse).
    std::array<double, 4> constants{0.0, 0.0, 0.0, 0.0};
    const std::array<const char*, 4> constant_keys{"area", "inertia_1", "inertia_2",
                                                   "torsion_constant"};
    bool any_constant = false;
    for (std::size_t k = 0; k < constant_keys.size(); ++k) {
      if (const auto value = reader.number(constant_keys[k])) {
        reader.require(constant_keys[k], *value > 0.0, "a section constant > 0", *value);
        constants[k] = *value;
        any_constant = true;
      }
    }
    if (any_constant)
      section.override_constants(constants[0], constants[1], constants[2], constants[3]);
    section_index[name] = static_cast<int>(scene.model.sections.size());
    scene.model.sections.push_back(NamedSection{name, section});
  }
}

/// Default b semi-axis direction: global z, or global y if the beam axis is
/// within about 2.6° of z (|e3 · ez| > 0.999).
Vec3 default_b_axis(const Vec3& unit_tangent) {
  return std::abs(unit_tangent.z()) > 0.999 ? Vec3::UnitY() : Vec3::UnitZ();
}

void SceneBuilder::read_beams(const TableReader& root) {
  std::set<std::string> seen;
  const std::vector<const toml::table*> tables = root.tables("beam");
  if (tables.empty()) root.fail("beam", "the scene needs at least one [[beam]]");
  Model& model = scene.model;
  long long total_elements = 0;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const TableReader reader(file, *tables[i], indexed("beam", i),
                             {"name", "start", "end", "arc_center", "arc_axis", "arc_angle_deg",
                              "elements", "element_type", "section", "material", "b_axis"});
    const std::string name = unique_name(reader, seen, "beam");
    if (name.find('.') != std::string::npos) {
      reader.fail("name", "beam name " + in_quotes(name) +
                              " must not contain '.' (node references are 'BEAM.start')");
    }
    int elements = reader.bounded_integer("elements", std::nullopt, 1, SceneLimits::kCeiling);
    if (refine != nullptr) {
      elements = multiplied(reader, "elements", elements, *refine, SceneLimits::kCeiling);
    }
    total_elements += elements;
    if (total_elements > scene.limits.max_elements) {
      fail_limit(reader, "elements", elements, total_elements, scene.limits.max_elements,
                 "elements", "max_elements", refine);
    }

    const std::string type_text = reader.string("element_type").value_or("quadratic");
    if (type_text != "linear" && type_text != "quadratic") {
      reader.fail("element_type",
                  "expected \"linear\" or \"quadratic\", found " + in_quotes(type_text));
    }
    const ElementType type = type_text == "linear" ? ElementType::linear : ElementType::quadratic;

    const std::string section_name = reader.required_string("section");
    const auto section = section_index.find(section_name);
    if (section == section_index.end()) {
      reader.fail(
          "section",
          "unknown section " + in_quotes(section_name) + " (defined: " +
              (section_index.empty() ? std::string("none") : join(seen_keys(section_index))) + ")");
    }
    const std::string material_name = reader.required_string("material");
    const auto material = material_index.find(material_name);
    if (material == material_index.end()) {
      reader.fail("material", "unknown material " + in_quotes(material_name) + " (defined: " +
                                  (material_index.empty() ? std::string("none")
                                                          : join(seen_keys(material_index))) +
                                  ")");
    }

    const Vec3 start = reader.required_vector("start");
    const bool is_arc =
        reader.has("arc_center") || reader.has("arc_axis") || reader.has("arc_angle_deg");
    Vec3 unit_tangent;
    Vec3 center, axis;
    double angle = 0.0;
    if (!is_arc) {
      if (!reader.has("end")) {
        reader.fail_missing("end",
                            "[x, y, z] of a straight beam, or arc_center, arc_axis and "
                            "arc_angle_deg of an arc");
      }
      const Vec3 end = reader.required_vector("end");
      const double length = (end - start).norm();
      if (!(length > 1e-12 * std::max(1.0, start.norm()))) {
        reader.fail("end", "zero-length beam: end equals start");
      }
      unit_tangent = (end - start) / length;
    } else {
      if (reader.has("end")) {
        reader.fail("end",
                    "a beam is either straight (start, end) or an arc (start, arc_center, "
                    "arc_axis, arc_angle_deg), not both");
      }
      center = reader.required_vector("arc_center");
      axis = reader.required_vector("arc_axis");
      const double angle_deg = reader.required_number("arc_angle_deg");
      if (!(axis.norm() > 0.0)) reader.fail("arc_axis", "expected a non-zero axis direction");
      axis.normalize();
      if (angle_deg == 0.0) reader.fail("arc_angle_deg", "expected a non-zero arc angle, found 0");
      angle = angle_deg * std::numbers::pi / 180.0;
      const Vec3 radius_vector = start - center;
      const double radius = radius_vector.norm();
      if (!(radius > 1e-12 * std::max(1.0, start.norm()))) {
        reader.fail("arc_center", "zero-radius arc: arc_center equals start");
      }
      if (std::abs(axis.dot(radius_vector)) > 1e-9 * radius) {
        reader.fail("arc_axis",
                    "arc_axis must be orthogonal to start − arc_center (the arc lies "
                    "in the plane through start normal to arc_axis)");
      }
      unit_tangent = (angle > 0.0 ? 1.0 : -1.0) * axis.cross(radius_vector).normalized();
    }

    Vec3 b_axis = default_b_axis(unit_tangent);
    if (const std::optional<Vec3> given = reader.vector("b_axis")) {
      const double norm = given->norm();
      if (!(norm > 0.0)) reader.fail("b_axis", "expected a non-zero direction, found [0, 0, 0]");
      if ((*given / norm - (*given / norm).dot(unit_tangent) * unit_tangent).norm() < 1e-8) {
        reader.fail("b_axis", "b_axis is parallel to the beam axis" +
                                  std::string(is_arc ? " (tangent at the start)" : "") +
                                  "; give a direction across the beam");
      }
      b_axis = *given;
    }

    try {
      if (is_arc) {
        add_arc_beam(model, name, center, start, axis, angle, elements, type, section->second,
                     material->second, b_axis);
      } else {
        add_straight_beam(model, name, start, reader.required_vector("end"), elements, type,
                          section->second, material->second, b_axis);
      }
    } catch (const std::invalid_argument& error) {
      throw SceneError(file, reader.path(), error.what());
    }
    const Beam& beam = model.beams.back();
    beam_index[name] = static_cast<int>(model.beams.size()) - 1;
    for (std::size_t k = 0; k < beam.nodes.size(); ++k)
      node_labels.push_back(name + "." + std::to_string(k));
  }
  support_of.assign(model.nodes.size(), std::array<int, 6>{-1, -1, -1, -1, -1, -1});
}

int SceneBuilder::resolve_node(const TableReader& table, std::string_view key) const {
  const std::string reference = table.required_string(key);
  const std::size_t dot = reference.find('.');
  const std::string expected_form = "expected \"BEAM.start\", \"BEAM.end\" or \"BEAM.<index>\"";
  if (dot == std::string::npos || dot == 0 || dot + 1 == reference.size()) {
    table.fail(key, expected_form + ", found " + in_quotes(reference));
  }
  const std::string beam_name = reference.substr(0, dot);
  const std::string where = reference.substr(dot + 1);
  const auto beam = beam_index.find(beam_name);
  if (beam == beam_index.end()) {
    table.fail(key, "unknown beam " + in_quotes(beam_name) + " in node reference " +
                        in_quotes(reference) + " (beams: " + join(seen_keys(beam_index)) + ")");
  }
  const std::vector<int>& nodes = scene.model.beams[beam->second].nodes;
  if (where == "start") return nodes.front();
  if (where == "end") return nodes.back();
  if (!std::all_of(where.begin(), where.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    table.fail(key, expected_form + ", found " + in_quotes(reference));
  }
  // Indices are those of the mesh as written; a refined mesh has `factor` times as
  // many intervals, so index k of the file is the same point as index k × factor.
  const std::size_t factor = refine != nullptr ? static_cast<std::size_t>(refine->factor) : 1;
  const std::size_t last = (nodes.size() - 1) / factor;
  if (where.size() > 9 || std::stoul(where) > last) {
    table.fail(key, "node index " + where + " out of range in " + in_quotes(reference) + ": beam " +
                        in_quotes(beam_name) + " has " + std::to_string(last + 1) +
                        " nodes (indices 0.." + std::to_string(last) + ")");
  }
  return nodes[std::stoul(where) * factor];
}

int SceneBuilder::multiplied(const TableReader& table, std::string_view key, int value,
                             const SceneOverrides::Factor& factor, long long limit) const {
  const long long product = static_cast<long long>(value) * factor.factor;
  if (product > limit) {
    throw SceneError(
        factor.origin.file, factor.origin.key,
        "factor " + std::to_string(factor.factor) + " makes " + table.key_path(key) + " of scene " +
            file + " " + std::to_string(product) + ", above the limit " + std::to_string(limit) +
            (factor.origin.line > 0 ? " (line " + std::to_string(factor.origin.line) + ")"
                                    : std::string()));
  }
  return static_cast<int>(product);
}

void SceneBuilder::fail_limit(const TableReader& table, std::string_view key, long long value,
                              long long total, long long limit, const std::string& what,
                              const std::string& limit_key,
                              const SceneOverrides::Factor* factor) const {
  const std::string raise = ", above the limit of " + std::to_string(limit) + " " + what +
                            " in a scene; if that is intended, raise it with [limits] " +
                            limit_key + " = N in the scene (at most " +
                            std::to_string(SceneLimits::kCeiling) + ")";
  if (factor != nullptr && factor->factor > 1) {
    throw SceneError(
        factor->origin.file, factor->origin.key,
        "factor " + std::to_string(factor->factor) + " makes " + table.key_path(key) +
            " of scene " + file + " " + std::to_string(value) + " (" + std::to_string(total) + " " +
            what + " up to there)" + raise +
            (factor->origin.line > 0 ? " (line " + std::to_string(factor->origin.line) + ")"
                                     : std::string()));
  }
  table.fail(key, "the scene has " + std::to_string(total) + " " + what + " up to here" + raise);
}

void SceneBuilder::read_supports(const TableReader& root) {
  const std::vector<const toml::table*> tables = root.tables("support");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const TableReader reader(file, *tables[i], indexed("support", i), {"node", "dofs", "driven"});
    Support support;
    support.node = resolve_node(reader, "node");
    support.driven = reader.boolean("driven", false);
    const toml::node* dofs = reader.find("dofs");
    if (dofs == nullptr || (dofs->is_string() && dofs->as_string()->get() == "all")) {
      support.dofs.fill(true);
    } else if (const toml::array* list = dofs->as_array()) {
      if (list->empty()) reader.fail("dofs", "expected \"all\" or a non-empty list of DOF names");
      for (const toml::node& entry : *list) {
        const auto* text = entry.as_string();
        const auto name = std::find(kDofNames.begin(), kDofNames.end(),
                                    text != nullptr ? std::string_view(text->get()) : "");
        if (name == kDofNames.end()) {
          reader.fail("dofs", "expected DOF names among " + join(kDofNames) + ", found " +
                                  (text != nullptr ? in_quotes(text->get()) : type_name(entry)));
        }
        const std::size_t k = static_cast<std::size_t>(name - kDofNames.begin());
        if (support.dofs[k]) reader.fail("dofs", "DOF " + in_quotes(*name) + " listed twice");
        support.dofs[k] = true;
      }
    } else {
      reader.fail("dofs",
                  "expected \"all\" or a list such as [\"ux\", \"uy\", \"uz\"], found " +
                      (dofs->is_string() ? in_quotes(dofs->as_string()->get()) : type_name(*dofs)));
    }
    const int index = static_cast<int>(scene.model.supports.size());
    for (std::size_t k = 0; k < 6; ++k) {
      if (!support.dofs[k]) continue;
      int& holder = support_of[static_cast<std::size_t>(support.node)][k];
      if (holder >= 0) {
        reader.fail("node", "DOF " + std::string(kDofNames[k]) + " of node " +
                                node_labels[static_cast<std::size_t>(support.node)] +
                                " is already held by support[" + std::to_string(holder) + "]");
      }
      holder = index;
    }
    scene.model.supports.push_back(support);
  }
}

void SceneBuilder::read_monitors(const TableReader& root) {
  std::set<std::string> seen;
  const std::vector<const toml::table*> tables = root.tables("monitor");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const TableReader reader(file, *tables[i], indexed("monitor", i), {"name", "node"});
    Monitor monitor;
    monitor.name = unique_name(reader, seen, "monitor");
    monitor.node = resolve_node(reader, "node");
    scene.model.monitors.push_back(monitor);
  }
}

void SceneBuilder::read_references(const TableReader& root) {
  static const std::array<const char*, 6> quantities{"ux", "uy", "uz", "rx", "ry", "rz"};
  const std::vector<const toml::table*> tables = root.tables("reference");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const TableReader reader(file, *tables[i], indexed("reference", i),
                             {"monitor", "quantity", "value", "scale", "tolerance", "source"});
    ReferenceValue reference;
    reference.monitor = reader.required_string("monitor");
    const bool known_monitor =
        std::any_of(scene.model.monitors.begin(), scene.model.monitors.end(),
                    [&](const Monitor& m) { return m.name == reference.monitor; });
    if (!known_monitor)
      reader.fail("monitor",
                  "expected the name of a [[monitor]], found " + in_quotes(reference.monitor));
    reference.quantity = reader.required_string("quantity");
    const auto found = std::find(quantities.begin(), quantities.end(), reference.quantity);
    if (found == quantities.end()) {
      reader.fail("quantity",
                  "expected one of ux, uy, uz, rx, ry, rz, found " + in_quotes(reference.quantity));
    }
    reference.component = static_cast<int>(found - quantities.begin());
    reference.value = reader.required_number("value");
    reference.scale = reader.number("scale").value_or(std::abs(reference.value));
    reader.require("scale", reference.scale > 0.0, "a scale > 0 (needed when value is 0)",
                   reference.scale);
    reference.tolerance = reader.number("tolerance").value_or(1e-3);
    reader.require("tolerance", reference.tolerance > 0.0, "a relative tolerance > 0",
                   reference.tolerance);
    reference.source = reader.string("source").value_or("");
    scene.references.push_back(reference);
  }
}

/// The motions of one step, merged per node, with the origin of every
/// prescribed DOF for conflict messages.
class StepMotions {
 public:
  StepMotions(const SceneBuilder& builder, LoadStep& step) : builder_(builder), step_(step) {}

  /// Prescribe `dofs` of `node` (values in `motion`) for the entry at `key`.
  void add(const TableReader& table, std::string_view key, const PrescribedMotion& motion) {
    const std::size_t node = static_cast<std::size_t>(motion.node);
    const std::string& label = builder_.node_labels[node];
    for (std::size_t k = 0; k < 6; ++k) {
      if (!motion.dofs[k]) continue;
      const int support = builder_.support_of[node][k];
      if (support >= 0 &&
          !builder_.scene.model.supports[static_cast<std::size_t>(support)].driven) {
        table.fail(key, "DOF " + std::string(kDofNames[k]) + " of node " + label +
                            " is held by the clamped support support[" + std::to_string(support) +
                            "] (driven = false) and cannot be moved; set driven = true there");
      }
      const auto earlier = origin_.find({motion.node, static_cast<int>(k)});
      if (earlier != origin_.end()) {
        table.fail(key, "DOF " + std::string(kDofNames[k]) + " of node " + label +
                            " is already prescribed in this step by " + earlier->second);
      }
      origin_[{motion.node, static_cast<int>(k)}] = table.path();
    }
    const auto existing = motion_of_node_.find(motion.node);
    if (existing == motion_of_node_.end()) {
      motion_of_node_[motion.node] = step_.motions.size();
      step_.motions.push_back(motion);
      return;
    }
    PrescribedMotion& merged = step_.motions[existing->second];
    for (std::size_t k = 0; k < 6; ++k) {
      if (!motion.dofs[k]) continue;
      merged.dofs[k] = true;
      if (k < 3) {
        merged.displacement[static_cast<Eigen::Index>(k)] =
            motion.displacement[static_cast<Eigen::Index>(k)];
      }
    }
    if (motion.dofs[3]) merged.rotation_vector = motion.rotation_vector;
  }

  bool prescribed(int node, int dof) const { return origin_.count({node, dof}) > 0; }

 private:
  const SceneBuilder& builder_;
  LoadStep& step_;
  std::map<int, std::size_t> motion_of_node_;
  std::map<std::pair<int, int>, std::string> origin_;
};

void SceneBuilder::read_steps(const TableReader& root) {
  std::set<std::string> seen;
  const std::vector<const toml::table*> tables = root.tables("step");
  if (tables.empty()) root.fail("step", "the scene needs at least one [[step]]");
  Model& model = scene.model;
  double previous_end_time = 0.0;
  long long total_substeps = 0;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const TableReader reader(
        file, *tables[i], indexed("step", i),
        {"name", "end_time", "substeps", "adaptive", "max_bisections", "motion", "wave", "load"});
    LoadStep step;
    if (reader.has("name")) {
      step.name = unique_name(reader, seen, "step");
    } else {
      step.name = "step" + std::to_string(i + 1);
      if (!seen.insert(step.name).second) {
        reader.fail_missing("name",
                            "the default name " + in_quotes(step.name) + " is already taken");
      }
    }
    step.end_time = reader.required_number("end_time");
    if (!(step.end_time > previous_end_time)) {
      reader.fail("end_time",
                  i == 0 ? "expected end_time > 0, found " + format_number(step.end_time)
                         : "expected end_time > step[" + std::to_string(i - 1) +
                               "].end_time = " + format_number(previous_end_time) +
                               " (strictly increasing), found " + format_number(step.end_time));
    }
    previous_end_time = step.end_time;
    step.substeps = reader.bounded_integer("substeps", std::nullopt, 1, SceneLimits::kCeiling);
    if (substeps != nullptr) {
      step.substeps =
          multiplied(reader, "substeps", step.substeps, *substeps, SceneLimits::kCeiling);
    }
    total_substeps += step.substeps;
    if (total_substeps > scene.limits.max_substeps) {
      fail_limit(reader, "substeps", step.substeps, total_substeps, scene.limits.max_substeps,
                 "sub-steps", "max_substeps", substeps);
    }
    step.adaptive = reader.boolean("adaptive", true);
    step.max_bisections = reader.bounded_integer("max_bisections", 10, 0, 60);

    StepMotions motions(*this, step);
    const std::vector<const toml::table*> motion_tables = reader.tables("motion");
    for (std::size_t j = 0; j < motion_tables.size(); ++j) {
      const TableReader motion_reader(
          file, *motion_tables[j], reader.key_path(indexed("motion", j)),
          {"node", "displacement", "rotation_axis", "rotation_angle_deg", "rotation_angle"});
      PrescribedMotion motion;
      motion.node = resolve_node(motion_reader, "node");
      if (const std::optional<Vec3> displacement = motion_reader.vector("displacement")) {
        motion.displacement = *displacement;
        motion.dofs[0] = motion.dofs[1] = motion.dofs[2] = true;
      }
      const bool has_degrees = motion_reader.has("rotation_angle_deg");
      const bool has_radians = motion_reader.has("rotation_angle");
      if (has_degrees && has_radians) {
        motion_reader.fail("rotation_angle", "give rotation_angle_deg or rotation_angle, not both");
      }
      const std::optional<Vec3> axis = motion_reader.vector("rotation_axis");
      if (axis.has_value() != (has_degrees || has_radians)) {
        motion_reader.fail(
            axis ? "rotation_axis" : (has_degrees ? "rotation_angle_deg" : "rotation_angle"),
            "a rotation needs both rotation_axis and rotation_angle_deg (or "
            "rotation_angle in rad)");
      }
      if (axis) {
        if (!(axis->norm() > 0.0)) motion_reader.fail("rotation_axis", "expected a non-zero axis");
        const double angle = has_degrees ? motion_reader.required_number("rotation_angle_deg") *
                                               std::numbers::pi / 180.0
                                         : motion_reader.required_number("rotation_angle");
        motion.rotation_vector = axis->normalized() * angle;
        motion.dofs[3] = motion.dofs[4] = motion.dofs[5] = true;
      }
      if (std::none_of(motion.dofs.begin(), motion.dofs.end(), [](bool d) { return d; })) {
        motion_reader.fail("node",
                           "a motion needs a displacement and/or a rotation "
                           "(rotation_axis with rotation_angle_deg)");
      }
      motions.add(motion_reader, "node", motion);
    }

    const std::vector<const toml::table*> wave_tables = reader.tables("wave");
    for (std::size_t j = 0; j < wave_tables.size(); ++j) {
      const TableReader wave_reader(
          file, *wave_tables[j], reader.key_path(indexed("wave", j)),
          {"beam", "component", "amplitude", "wavelength", "along", "phase"});
      const std::string beam_name = wave_reader.required_string("beam");
      const auto beam = beam_index.find(beam_name);
      if (beam == beam_index.end()) {
        wave_reader.fail("beam", "unknown beam " + in_quotes(beam_name) +
                                     " (beams: " + join(seen_keys(beam_index)) + ")");
      }
      const std::string component = wave_reader.required_string("component");
      const auto dof = std::find(kDofNames.begin(), kDofNames.begin() + 3, component);
      if (dof == kDofNames.begin() + 3) {
        wave_reader.fail("component",
                         "expected \"ux\", \"uy\" or \"uz\", found " + in_quotes(component));
      }
      const double amplitude = wave_reader.required_number("amplitude");
      const double wavelength = wave_reader.required_number("wavelength");
      wave_reader.require("wavelength", wavelength > 0.0, "a wavelength > 0", wavelength);
      const std::string along = wave_reader.required_string("along");
      if (along != "x" && along != "y" && along != "z") {
        wave_reader.fail("along", "expected \"x\", \"y\" or \"z\", found " + in_quotes(along));
      }
      const Eigen::Index along_index = along[0] - 'x';
      const double phase = wave_reader.number("phase").value_or(0.0);
      const std::size_t k = static_cast<std::size_t>(dof - kDofNames.begin());
      for (const int node : model.beams[beam->second].nodes) {
        PrescribedMotion motion;
        motion.node = node;
        motion.dofs[k] = true;
        const double coordinate = model.nodes[node].reference_position[along_index];
        motion.displacement[static_cast<Eigen::Index>(k)] =
            amplitude * std::sin(2.0 * std::numbers::pi * coordinate / wavelength + phase);
        motions.add(wave_reader, "beam", motion);
      }
    }

    const std::vector<const toml::table*> load_tables = reader.tables("load");
    for (std::size_t j = 0; j < load_tables.size(); ++j) {
      const TableReader load_reader(file, *load_tables[j], reader.key_path(indexed("load", j)),
                                    {"node", "force", "moment"});
      NodalLoad load;
      load.node = resolve_node(load_reader, "node");
      const std::optional<Vec3> force = load_reader.vector("force");
      const std::optional<Vec3> moment = load_reader.vector("moment");
      if (!force && !moment) load_reader.fail("node", "a load needs a force and/or a moment");
      load.force = force.value_or(Vec3::Zero());
      load.moment = moment.value_or(Vec3::Zero());
      for (std::size_t k = 0; k < 6; ++k) {
        const double value = k < 3 ? load.force[static_cast<Eigen::Index>(k)]
                                   : load.moment[static_cast<Eigen::Index>(k - 3)];
        if (value == 0.0) continue;
        const std::size_t node = static_cast<std::size_t>(load.node);
        if (support_of[node][k] >= 0 || motions.prescribed(load.node, static_cast<int>(k))) {
          load_reader.fail(k < 3 ? "force" : "moment",
                           "load on DOF " + std::string(kDofNames[k]) + " of node " +
                               node_labels[node] +
                               " has no effect: that DOF is held by a support or a motion");
        }
      }
      step.loads.push_back(load);
    }
    model.steps.push_back(std::move(step));
  }
}

void SceneBuilder::read_contact(const TableReader& root) {
  const toml::table* table = root.table("contact");
  if (table == nullptr) return;
  std::vector<std::string_view> allowed{"formulation", "penalty", "penalty_rule",
                                        "margin",      "screen",  "tunnelling_guard"};
  for (const FormulationEntry& entry : formulation_registry()) allowed.push_back(entry.name);
  const TableReader reader(file, *table, "contact", allowed);
  ContactSettings& contact = scene.contact;
  // The formulation first: an unknown name is reported before any parameter.
  const std::string name = reader.string("formulation").value_or("none");
  if (name != "none") {
    const FormulationEntry* entry = find_formulation(name);
    if (entry == nullptr) {
      std::vector<std::string> names = accepted_formulation_names();
      const std::vector<std::string_view> views(names.begin(), names.end());
      const std::string_view closest = closest_name(name, views);
      reader.fail("formulation",
                  "unknown formulation " + in_quotes(name) +
                      (closest.empty() ? "" : " (did you mean " + in_quotes(closest) + "?)") +
                      "; registered: " + formulation_names_with_aliases());
    }
    contact.formulation = entry->name;
  }
  if (const std::optional<double> penalty = reader.number("penalty")) {
    reader.require("penalty", *penalty > 0.0, "a penalty > 0", *penalty);
    contact.penalty = *penalty;
  }
  contact.penalty_rule = reader.string("penalty_rule").value_or("");
  contact.margin = reader.number("margin").value_or(contact.margin);
  contact.screen = reader.boolean("screen", contact.screen);
  contact.tunnelling_guard = reader.boolean("tunnelling_guard", contact.tunnelling_guard);
  for (const FormulationEntry& entry : formulation_registry()) {
    const toml::table* own = reader.table(entry.name);
    if (own == nullptr) continue;
    FormulationTable& values = contact.tables[entry.name];
    for (auto&& [key, node] : *own) {
      SettingValue value;
      value.line = static_cast<int>(node.source().begin.line);
      if (node.is_boolean()) {
        value.value = node.as_boolean()->get();
      } else if (node.is_integer()) {
        value.value = static_cast<long long>(node.as_integer()->get());
      } else if (node.is_floating_point()) {
        const double number = node.as_floating_point()->get();
        if (!std::isfinite(number) || std::abs(number) > kMaxMagnitude) {
          throw SceneError(
              file, "contact." + entry.name + "." + std::string(key.str()),
              (std::isfinite(number) ? magnitude_message(number)
                                     : "expected a finite number, found " + format_number(number)) +
                  line_suffix(node.source()));
        }
        value.value = number;
      } else if (node.is_string()) {
        value.value = node.as_string()->get();
      } else {
        throw SceneError(file, "contact." + entry.name + "." + std::string(key.str()),
                         "expected a number, a boolean or a string, found " + type_name(node) +
                             line_suffix(node.source()));
      }
      values[std::string(key.str())] = value;
    }
  }
  if (contact.formulation != "none" && contact.penalty == 0.0) {
    const auto own = contact.tables.find(contact.formulation);
    if (own == contact.tables.end() || own->second.count("penalty") == 0) {
      reader.fail_missing("penalty", "a number > 0 for formulation " +
                                         in_quotes(contact.formulation) +
                                         ", or penalty in [contact." + contact.formulation + "]");
    }
  }
  try {
    check_contact_settings(scene.model, contact);
  } catch (const ContactSettingsError& error) {
    throw SceneError(file, error.key(), error.message());
  } catch (const std::invalid_argument& error) {
    throw SceneError(file, "contact", error.what());
  }
}

void SceneBuilder::read_output(const TableReader& root) {
  const toml::table* table = root.table("output");
  if (table == nullptr) return;
  const TableReader reader(file, *table, "output",
                           {"vtk", "vtk_format", "vtk_every", "vtk_interval",
                            "surface_points_theta", "surface_points_zeta"});
  OutputSettings& output = scene.output;
  output.vtk = reader.boolean("vtk", output.vtk);
  if (const std::optional<std::string> format = reader.string("vtk_format")) {
    if (*format == "binary") {
      output.vtk_format = VtkFormat::binary;
    } else if (*format == "ascii") {
      output.vtk_format = VtkFormat::ascii;
    } else {
      reader.fail("vtk_format", "expected \"binary\" or \"ascii\", found \"" + *format + "\"");
    }
  }
  output.vtk_every = reader.bounded_integer("vtk_every", output.vtk_every, 1, 100000000);
  if (const std::optional<double> interval = reader.number("vtk_interval")) {
    reader.require("vtk_interval", *interval >= 0.0, "a time interval ≥ 0", *interval);
    output.vtk_interval = *interval;
  }
  output.surface_points_theta =
      reader.bounded_integer("surface_points_theta", output.surface_points_theta, 3, 100000);
  output.surface_points_zeta =
      reader.bounded_integer("surface_points_zeta", output.surface_points_zeta, 1, 100000);
}

}  // namespace

namespace {

/// A TOML path set by an override, with the override.
struct TouchedKey {
  std::string path;
  const OverrideOrigin* origin;
  std::string value;  ///< as text, for messages
};

std::string setting_text(const SettingValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return "\"" + v + "\"";
        } else if constexpr (std::is_same_v<T, double>) {
          return format_number(v);
        } else {
          return std::to_string(v);
        }
      },
      value.value);
}

void assign(toml::table& table, const std::string& key, const SettingValue& value) {
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, long long>) {
          table.insert_or_assign(key, static_cast<int64_t>(v));
        } else {
          table.insert_or_assign(key, v);
        }
      },
      value.value);
}

std::string with_origin_line(const OverrideOrigin& origin) {
  return origin.line > 0 ? " (line " + std::to_string(origin.line) + ")" : std::string();
}

/// The canonical name of a formulation given by name or alias, "none", or empty
/// when unknown (the reader then reports it).
std::string canonical_formulation(const std::string& name) {
  if (name == "none") return name;
  const FormulationEntry* entry = find_formulation(name);
  return entry == nullptr ? std::string() : entry->name;
}

/// Writes the value overrides into the tree; returns what they set.
std::vector<TouchedKey> apply_overrides(toml::table& root, const SceneOverrides& overrides,
                                        const std::string& file) {
  std::vector<TouchedKey> touched;
  if (overrides.convergence) {
    if (root.get("solver") == nullptr) root.insert("solver", toml::table{});
    if (toml::table* solver = root.get("solver")->as_table()) {
      solver->insert_or_assign("convergence", overrides.convergence->test);
      touched.push_back({"solver.convergence", &overrides.convergence->origin,
                         in_quotes(overrides.convergence->test)});
    }
  }
  if (!overrides.formulation && !overrides.penalty && overrides.settings.empty()) return touched;
  if (root.get("contact") == nullptr) root.insert("contact", toml::table{});
  toml::table* contact = root.get("contact")->as_table();
  if (contact == nullptr) return touched;  // the reader reports "contact" as not a table

  std::string formulation = "none";
  if (const toml::node* given = contact->get("formulation"); given && given->is_string()) {
    formulation = canonical_formulation(given->as_string()->get());
  }
  if (overrides.formulation) {
    const SceneOverrides::Formulation& chosen = *overrides.formulation;
    formulation = canonical_formulation(chosen.name);
    if (formulation.empty()) {
      const std::vector<std::string> names = accepted_formulation_names();
      const std::vector<std::string_view> views(names.begin(), names.end());
      const std::string_view closest = closest_name(chosen.name, views);
      throw SceneError(chosen.origin.file, chosen.origin.key,
                       "unknown formulation " + in_quotes(chosen.name) +
                           (closest.empty() ? "" : " (did you mean " + in_quotes(closest) + "?)") +
                           "; registered: " + formulation_names_with_aliases() +
                           with_origin_line(chosen.origin));
    }
    contact->insert_or_assign("formulation", formulation);
    touched.push_back({"contact.formulation", &chosen.origin, in_quotes(formulation)});
  }
  const auto own_table = [&](const std::string& name) -> toml::table* {
    if (contact->get(name) == nullptr) contact->insert(name, toml::table{});
    return contact->get(name)->as_table();
  };
  if (overrides.penalty) {
    const SceneOverrides::Penalty& penalty = *overrides.penalty;
    if (formulation == "none" || formulation.empty()) {
      throw SceneError(penalty.origin.file, penalty.origin.key,
                       "scene " + file +
                           " runs without a contact formulation (formulation = none): a "
                           "penalty applies to a formulation's contact" +
                           with_origin_line(penalty.origin));
    }
    if (toml::table* own = own_table(formulation)) {
      own->insert_or_assign("penalty", penalty.value);
      touched.push_back(
          {"contact." + formulation + ".penalty", &penalty.origin, format_number(penalty.value)});
    }
  }
  for (const SceneOverrides::Setting& setting : overrides.settings) {
    std::string name = canonical_formulation(setting.formulation);
    if (name.empty()) name = setting.formulation;  // unknown: the [contact] reader rejects it
    toml::table* own = own_table(name);
    if (own == nullptr) continue;
    assign(*own, setting.key, setting.value);
    touched.push_back(
        {"contact." + name + "." + setting.key, &setting.origin, setting_text(setting.value)});
    touched.push_back({"contact." + name, &setting.origin, setting_text(setting.value)});
  }
  return touched;
}

}  // namespace

Scene parse_scene(const std::string& toml_text, const std::string& file,
                  const SceneOverrides& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, file);
  } catch (const toml::parse_error& error) {
    const toml::source_position& at = error.source().begin;
    throw SceneError(file, "",
                     "TOML syntax error at line " + std::to_string(at.line) + ", column " +
                         std::to_string(at.column) + ": " + std::string(error.description()));
  }
  const std::vector<TouchedKey> touched = apply_overrides(root, overrides, file);
  SceneBuilder builder;
  builder.file = file;
  builder.scene.source = file;
  if (overrides.refine) builder.refine = &*overrides.refine;
  if (overrides.substeps) builder.substeps = &*overrides.substeps;
  try {
    builder.read(root);
  } catch (const SceneError& error) {
    // An error in a value an override set is the override's: name its origin.
    const TouchedKey* cause = nullptr;
    for (const TouchedKey& key : touched) {
      if (key.path == error.key()) {
        cause = &key;
        break;
      }
    }
    if (cause == nullptr && overrides.formulation && error.file() == file &&
        error.key().starts_with("contact")) {
      for (const TouchedKey& key : touched) {
        if (key.path == "contact.formulation") cause = &key;  // the formulation chosen
      }
    }
    if (cause == nullptr) throw;
    throw SceneError(cause->origin->file, cause->origin->key,
                     error.message() + " [" + cause->path + " = " + cause->value +
                         " set in scene " + file + "]" + with_origin_line(*cause->origin));
  }
  return std::move(builder.scene);
}

double estimated_vtk_output_mb(const Model& model, const OutputSettings& output) {
  if (!output.vtk) return 0.0;
  double substeps = 0.0;
  for (const LoadStep& step : model.steps) substeps += step.substeps;
  const double files = std::floor(substeps / std::max(1, output.vtk_every)) + 1.0;
  const double elements = static_cast<double>(model.elements.size());
  const double points = elements * (output.surface_points_zeta + 1.0) * output.surface_points_theta;
  const double cells = elements * output.surface_points_zeta * output.surface_points_theta;
  return files * (120.0 * points + 40.0 * cells) / 1e6;
}

void check_output_limit(const Scene& scene) {
  const double estimate = estimated_vtk_output_mb(scene.model, scene.output);
  if (estimate <= static_cast<double>(scene.limits.max_output_mb)) return;
  throw SceneError(
      scene.source.string(), "limits.max_output_mb",
      "the VTK output is estimated at " + format_number(std::ceil(estimate)) + " MB (" +
          std::to_string(scene.model.elements.size()) + " elements × " +
          std::to_string(scene.output.surface_points_zeta) + " × " +
          std::to_string(scene.output.surface_points_theta) +
          " surface points per element, one file every " + std::to_string(scene.output.vtk_every) +
          " sub-steps), above the limit of " + std::to_string(scene.limits.max_output_mb) +
          " MB; set [output] vtk = false (or run with --no-vtk), raise vtk_every, lower "
          "surface_points_theta or surface_points_zeta, or if that is intended raise the "
          "limit with [limits] max_output_mb = N (at most " +
          std::to_string(SceneLimits::kCeiling) + ")");
}

Scene read_scene(const std::filesystem::path& file, const SceneOverrides& overrides) {
  std::ifstream stream(file, std::ios::binary);
  if (!std::filesystem::is_regular_file(file) || !stream) {
    throw SceneError(file.string(), "", "cannot open the scene file (does it exist?)");
  }
  std::ostringstream text;
  text << stream.rdbuf();
  Scene scene = parse_scene(text.str(), file.string(), overrides);
  scene.source = file;
  return scene;
}

}  // namespace bc
