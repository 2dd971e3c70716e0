#include "benchmarks/harness/run_output.hpp"
#include "benchmarks/harness/process.hpp"

#include "benchmarks/harness/output_files.hpp"
#include "benchmarks/harness/provenance.hpp"
#include "benchmarks/harness/vtu_writer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace bc {
namespace {

// Adds the time between its construction and destruction to `total`.
struct OutputTimer {
  double& total;
  std::chrono::steady_clock::time_point start;
  ~OutputTimer() {
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

namespace fs = std::filesystem;

constexpr int kCsvDigits = 15;
constexpr const char* kContactsHeader =
    "substep,time,beam_a,element_a,beam_b,element_b,point,zeta_a,theta_a,zeta_b,theta_b,gap,fx,"
    "fy,fz,x,y,z,status,local_iterations,verified_gap,verify_disagreement,verify_tolerance,verify_"
    "method";
constexpr int kVtuDigits = 10;

constexpr int kVtkVertex = 1;
constexpr int kVtkPolyLine = 4;
constexpr int kVtkQuad = 9;

constexpr int kKindSurface = 0;
constexpr int kKindCenterline = 1;
constexpr int kKindContact = 2;

void append_number(std::string& out, double value, int digits) {
  char buffer[40];
  const int length = std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  out.append(buffer, static_cast<std::size_t>(length));
}

/// Number of non-finite entries of a matrix or vector.
template <typename Derived>
long count_nonfinite(const Eigen::MatrixBase<Derived>& m) {
  long count = 0;
  for (Eigen::Index i = 0; i < m.size(); ++i) count += std::isfinite(m.derived().data()[i]) ? 0 : 1;
  return count;
}

/// A CSV field holding text, quoted (RFC 4180) when it contains a separator or quote.
std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) {
    if (ch == '"') quoted += '"';
    quoted += ch;
  }
  quoted += '"';
  return quoted;
}

/// One CSV row being built; remembers how many non-finite numbers were offered.
class CsvRow {
 public:
  CsvRow& number(double value) {
    separate();
    if (std::isfinite(value)) {
      append_number(text_, value, kCsvDigits);
    } else {
      ++nonfinite_;
    }
    return *this;
  }
  CsvRow& vector(const Vec3& v) { return number(v.x()).number(v.y()).number(v.z()); }
  /// An empty field when the value does not apply.
  CsvRow& optional_number(const std::optional<double>& value) {
    if (value) return number(*value);
    separate();
    return *this;
  }
  CsvRow& integer(long value) {
    separate();
    text_ += std::to_string(value);
    return *this;
  }
  CsvRow& text(const std::string& value) {
    separate();
    text_ += csv_text(value);
    return *this;
  }
  long nonfinite() const { return nonfinite_; }
  const std::string& str() const { return text_; }

 private:
  void separate() {
    if (!first_) text_ += ',';
    first_ = false;
  }
  std::string text_;
  long nonfinite_ = 0;
  bool first_ = true;
};

std::string join_csv(const std::string& header, const std::vector<std::string>& rows) {
  std::size_t size = header.size() + 1;
  for (const std::string& row : rows) size += row.size() + 1;
  std::string out;
  out.reserve(size);
  out += header;
  out += '\n';
  for (const std::string& row : rows) {
    out += row;
    out += '\n';
  }
  return out;
}

/// Surface points Γ(ζ_j, θ_i) of every element in VTU order (docs/formulation.md (3.6)):
/// x(ζ) = N1 x_A + N2 x_B, Q(ζ) = N1 Q_A + N2 Q_B, Γ = x(ζ) + Q(ζ) c(θ).
std::vector<Vec3> surface_points(const Model& model, const OutputSettings& output,
                                 const std::vector<Vec3>& positions,
                                 const std::vector<Mat3>& rotations) {
  const int stations = output.surface_points_zeta + 1;
  const int around = output.surface_points_theta;
  std::vector<Vec3> section_boundary;
  std::vector<Vec3> points;
  points.reserve(model.elements.size() * static_cast<std::size_t>(stations * around));
  for (const Element& element : model.elements) {
    const SuperellipseSection& section = model.section_of(element);
    section_boundary.clear();
    for (int i = 0; i < around; ++i) {
      const double theta = 2.0 * std::numbers::pi * i / around;
      section_boundary.push_back(section.point(theta).c);
    }
    const int node_a = element.nodes[0];
    const int node_b = element.nodes[1];
    for (int j = 0; j < stations; ++j) {
      const double zeta = -1.0 + 2.0 * j / output.surface_points_zeta;
      const double n1 = 0.5 * (1.0 - zeta);
      const double n2 = 0.5 * (1.0 + zeta);
      const Vec3 x = n1 * positions[node_a] + n2 * positions[node_b];
      const Mat3 q = n1 * rotations[node_a] + n2 * rotations[node_b];
      for (const Vec3& c : section_boundary) points.push_back(x + q * c);
    }
  }
  return points;
}

std::string step_file_name(int substep) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "step_%05d.vtu", substep);
  return buffer;
}

void check_node_index(int node, int node_total, const std::string& what) {
  if (node < 0 || node >= node_total) {
    throw std::invalid_argument(what + " refers to node " + std::to_string(node) +
                                ", outside the model's " + std::to_string(node_total) + " nodes");
  }
}

}  // namespace

RunRecorder::RunRecorder(const Scene& scene, std::filesystem::path output_dir,
                         std::string formulation)
    : scene_(scene), output_dir_(std::move(output_dir)) {
  if (formulation != "none") formulation_ = std::move(formulation);
  const OutputSettings& output = scene_.output;
  if (output.vtk_every < 1) {
    throw std::invalid_argument("output.vtk_every must be ≥ 1, got " +
                                std::to_string(output.vtk_every));
  }
  if (!(output.vtk_interval >= 0.0) || !std::isfinite(output.vtk_interval)) {
    throw std::invalid_argument("output.vtk_interval must be finite and ≥ 0, got " +
                                std::to_string(output.vtk_interval));
  }
  if (output.surface_points_zeta < 1) {
    throw std::invalid_argument("output.surface_points_zeta must be ≥ 1, got " +
                                std::to_string(output.surface_points_zeta));
  }
  if (output.surface_points_theta < 3) {
    throw std::invalid_argument("output.surface_points_theta must be ≥ 3, got " +
                                std::to_string(output.surface_points_theta));
  }
  const Model& model = scene_.model;
  const int node_total = static_cast<int>(model.nodes.size());
  for (const Monitor& monitor : model.monitors) {
    check_node_index(monitor.node, node_total, "monitor '" + monitor.name + "'");
  }
  for (const Element& element : model.elements) {
    check_node_index(element.nodes[0], node_total, "an element");
    check_node_index(element.nodes[1], node_total, "an element");
    if (element.beam < 0 || element.beam >= static_cast<int>(model.beams.size())) {
      throw std::invalid_argument("an element refers to beam " + std::to_string(element.beam));
    }
  }
  for (const Beam& beam : model.beams) {
    for (int node : beam.nodes) check_node_index(node, node_total, "beam '" + beam.name + "'");
  }

  create_output_folder(output_dir_);

  Snapshot reference;
  reference.substep = 0;
  reference.time = 0.0;
  for (const Node& node : model.nodes) {
    reference.positions.push_back(node.reference_position);
    reference.rotations.push_back(node.reference_rotation);
  }
  reference_surface_ = surface_points(model, output, reference.positions, reference.rotations);

  CsvRow initial_monitors;
  initial_monitors.number(0.0);
  for (std::size_t m = 0; m < model.monitors.size(); ++m) {
    for (int k = 0; k < 12; ++k) initial_monitors.number(0.0);
  }
  monitor_rows_.push_back(initial_monitors.str());

  if (output.vtk) {
    create_output_folder(output_dir_ / "vtk");
    write_vtu(reference);
  }
}

void RunRecorder::record_iteration(const NewtonRecord& record) {
  if (finished_) throw std::logic_error("RunRecorder::record_iteration after finish");
  CsvRow row;
  row.integer(record.substep)
      .number(record.time)
      .integer(record.iteration)
      .number(record.l_error)
      .optional_number(record.iteration == 0 ? std::nullopt : std::optional(record.d_error));
  if (row.nonfinite() > 0) {
    nonfinite_dropped_ += row.nonfinite();
    return;
  }
  newton_rows_.push_back(row.str());
}

void RunRecorder::record_substep(const SubstepRecord& record, const ModelState& committed_state,
                                 const std::vector<NodeReaction>& reactions,
                                 const std::vector<ContactReport>& contacts,
                                 const std::vector<ContactCertificate>* certificates) {
  if (finished_) throw std::logic_error("RunRecorder::record_substep after finish");
  if ((certificates != nullptr) != verification_.has_value() ||
      (certificates != nullptr && certificates->size() != contacts.size())) {
    throw std::invalid_argument(
        "RunRecorder::record_substep: certificates must be given, one per contact, exactly when "
        "verification is enabled");
  }
  const auto output_start = std::chrono::steady_clock::now();
  const OutputTimer timer{output_time_s_, output_start};
  const Model& model = scene_.model;
  const std::size_t node_total = model.nodes.size();
  if (committed_state.position_converged.size() != node_total ||
      committed_state.rotation_converged.size() != node_total ||
      committed_state.rotation_total.size() != node_total) {
    throw std::invalid_argument("RunRecorder::record_substep: the state does not have " +
                                std::to_string(node_total) + " nodes");
  }
  if (reactions.size() != node_total) {
    throw std::invalid_argument("RunRecorder::record_substep: " + std::to_string(reactions.size()) +
                                " reactions for " + std::to_string(node_total) + " nodes");
  }
  const int beam_total = static_cast<int>(model.beams.size());
  for (const ContactReport& contact : contacts) {
    if (contact.beam_a < 0 || contact.beam_a >= beam_total || contact.beam_b < 0 ||
        contact.beam_b >= beam_total) {
      throw std::invalid_argument(
          "RunRecorder::record_substep: a contact between beams " + std::to_string(contact.beam_a) +
          " and " + std::to_string(contact.beam_b) + " of " + std::to_string(beam_total));
    }
  }

  CsvRow step;
  step.integer(record.substep)
      .number(record.time)
      .integer(record.iterations)
      .integer(record.converged ? 1 : 0)
      .integer(record.bisections);
  if (step.nonfinite() > 0) {
    nonfinite_dropped_ += step.nonfinite();
  } else {
    step_rows_.push_back(step.str());
  }
  iterations_per_substep_.push_back(record.iterations);

  CsvRow monitors;
  monitors.number(record.time);
  for (const Monitor& monitor : model.monitors) {
    const int node = monitor.node;
    monitors.vector(committed_state.position_converged[node] - model.nodes[node].reference_position)
        .vector(committed_state.rotation_total[node])
        .vector(reactions[node].force)
        .vector(reactions[node].moment);
  }
  if (monitors.nonfinite() > 0) {
    nonfinite_dropped_ += monitors.nonfinite();
  } else {
    monitor_rows_.push_back(monitors.str());
  }

  std::vector<ContactReport> finite_contacts;
  finite_contacts.reserve(contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const ContactReport& contact = contacts[c];
    CsvRow row;
    row.integer(record.substep)
        .number(record.time)
        .text(model.beams[contact.beam_a].name)
        .integer(contact.element_a)
        .text(model.beams[contact.beam_b].name)
        .integer(contact.element_b)
        .integer(contact.point)
        .number(contact.zeta_a)
        .optional_number(contact.theta_a)
        .number(contact.zeta_b)
        .optional_number(contact.theta_b)
        .number(contact.gap)
        .vector(contact.force_on_a)
        .vector(contact.point_a)
        .text(std::string(to_string(contact.status)))
        .integer(contact.local_iterations);
    if (certificates != nullptr) {
      const ContactCertificate& certificate = (*certificates)[c];
      record_certificate(certificate);
      row.optional_number(certificate.checked() ? std::optional(certificate.independent_gap)
                                                : std::nullopt)
          .optional_number(certificate.checked() ? std::optional(certificate.disagreement)
                                                 : std::nullopt)
          .optional_number(certificate.checked() ? std::optional(certificate.tolerance)
                                                 : std::nullopt)
          .text(std::string(to_string(certificate.method)));
    } else {
      row.text("").text("").text("").text("");
    }
    const long nonfinite_points = count_nonfinite(contact.point_b);
    if (row.nonfinite() + nonfinite_points > 0) {
      nonfinite_dropped_ += row.nonfinite() + nonfinite_points;
      continue;
    }
    finite_contacts.push_back(contact);
    if (formulation_) contact_rows_.push_back(row.str());
  }

  if (next_snapshot_ < snapshot_times_.size()) {
    write_due_snapshots(Snapshot{record.substep, record.time, committed_state.position_converged,
                                 committed_state.rotation_converged, finite_contacts});
  }
  if (!scene_.output.vtk) return;
  Snapshot snapshot{record.substep, record.time, committed_state.position_converged,
                    committed_state.rotation_converged, std::move(finite_contacts)};
  const OutputSettings& output = scene_.output;
  const bool interval_elapsed = record.time >= last_vtu_time_ + output.vtk_interval * (1.0 - 1e-9);
  if (record.substep % output.vtk_every == 0 && interval_elapsed) {
    output_vtu(std::move(snapshot));
    pending_last_.reset();
  } else {
    pending_last_ = std::move(snapshot);
  }
}

void RunRecorder::record_certificate(const ContactCertificate& certificate) {
  Verification& v = *verification_;
  ++v.method_counts[static_cast<int>(certificate.method)];
  if (!certificate.checked()) {
    ++v.skipped;
    ++v.skipped_reasons[certificate.skipped_reason];
    return;
  }
  ++v.checked;
  if (certificate.above_tolerance()) ++v.above_tolerance;
  if (std::isfinite(certificate.disagreement)) {
    v.largest_disagreement = std::max(v.largest_disagreement, certificate.disagreement);
    if (certificate.tolerance > 0.0) {
      v.largest_relative =
          std::max(v.largest_relative, certificate.disagreement / certificate.tolerance);
    }
  }
}

void RunRecorder::finish(const SolveResult& result, const ContactStatistics* contact_statistics,
                         double wall_time_s) {
  if (finished_) throw std::logic_error("RunRecorder::finish called twice");
  finished_ = true;
  if (pending_last_) {
    output_vtu(std::move(*pending_last_));
    pending_last_.reset();
  }
  {
    const OutputTimer timer{output_time_s_, std::chrono::steady_clock::now()};
    stop_background(true);
  }
  nonfinite_dropped_ += vtu_nonfinite_;
  vtu_nonfinite_ = 0;

  if (!snapshot_times_.empty()) {
    write_file_atomically(output_dir_ / "snapshots" / "index.csv",
                          join_csv("snapshot,requested_time,substep,time,file", snapshot_rows_));
  }

  const Model& model = scene_.model;
  write_file_atomically(output_dir_ / "newton.csv",
                        join_csv("substep,time,iteration,l_error,d_error", newton_rows_));
  write_file_atomically(output_dir_ / "steps.csv",
                        join_csv("substep,time,iterations,converged,bisections", step_rows_));
  std::string monitor_header = "time";
  for (const Monitor& monitor : model.monitors) {
    for (const char* quantity :
         {"ux", "uy", "uz", "rx", "ry", "rz", "fx", "fy", "fz", "mx", "my", "mz"}) {
      monitor_header += ',';
      monitor_header += csv_text(monitor.name + "." + quantity);
    }
  }
  write_file_atomically(output_dir_ / "monitors.csv", join_csv(monitor_header, monitor_rows_));
  if (formulation_) {
    write_file_atomically(output_dir_ / "contacts.csv", join_csv(kContactsHeader, contact_rows_));
  }

  const auto finite_or_null = [this](double value) -> nlohmann::ordered_json {
    if (std::isfinite(value)) return value;
    ++nonfinite_dropped_;
    return nullptr;
  };
  nlohmann::ordered_json summary;
  summary["schema_version"] = kSummarySchemaVersion;
  const nlohmann::json provenance = provenance_json();
  summary["program"] = provenance["program"];
  summary["machine"] = provenance["machine"];
  summary["scene"] = scene_.name;
  summary["formulation"] = formulation_ ? nlohmann::ordered_json(*formulation_) : nullptr;
  summary["converged"] = result.converged;
  summary["substeps"] = result.substeps;
  summary["bisections"] = result.bisections;
  summary["nonfinite_attempts"] = result.nonfinite_attempts;
  nlohmann::ordered_json tunnelling;
  tunnelling["guard"] = formulation_.has_value() && scene_.contact.tunnelling_guard;
  tunnelling["detected"] = result.tunnelling_detected;
  tunnelling["bisections"] = result.tunnelling_bisections;
  summary["tunnelling"] = std::move(tunnelling);
  summary["line_search"] = {{"shortened_steps", result.line_search_shortened},
                            {"extra_residuals", result.line_search_residuals}};
  summary["newton_iterations"] = result.newton_iterations;
  summary["wall_time_s"] = finite_or_null(wall_time_s);
  summary["peak_rss_kb"] = own_peak_rss_kb();
  summary["output_time_s"] = finite_or_null(output_time_s_);
  summary["solve_time_s"] = std::isfinite(wall_time_s)
                                ? nlohmann::json(wall_time_s - output_time_s_)
                                : nlohmann::json(nullptr);
  summary["final_time"] = finite_or_null(result.final_time);
  summary["failure"] = result.failure;
  summary["assembly_time_s"] = finite_or_null(result.assembly_time_s);
  summary["linear_solve_time_s"] = finite_or_null(result.linear_solve_time_s);
  {
    const LinearSolverStatistics& linear = result.linear_solver;
    summary["linear_solver"] = {{"ordering", linear.ordering},
                                {"factorizations", linear.factorizations},
                                {"analyses", linear.analyses},
                                {"supernodal_attempts", linear.supernodal_attempts},
                                {"supernodal_failures", linear.supernodal_failures},
                                {"lu_fallbacks", linear.lu_fallbacks},
                                {"factor_nonzeros", finite_or_null(linear.factor_nonzeros)},
                                {"factor_flops", finite_or_null(linear.factor_flops)}};
  }
  int iterations_max = 0;
  double iterations_sum = 0.0;
  for (int iterations : iterations_per_substep_) {
    iterations_max = std::max(iterations_max, iterations);
    iterations_sum += iterations;
  }
  summary["iterations_per_substep_max"] = iterations_max;
  summary["iterations_per_substep_mean"] =
      iterations_per_substep_.empty()
          ? 0.0
          : iterations_sum / static_cast<double>(iterations_per_substep_.size());
  if (contact_statistics != nullptr) {
    const ContactStatistics& statistics = *contact_statistics;
    nlohmann::ordered_json used = nlohmann::ordered_json::object();
    for (const auto& [key, value] : contact_settings_) used[key] = value;
    summary["contact_settings"] = std::move(used);
    summary["max_penetration"] = finite_or_null(statistics.max_penetration);
    summary["active_contacts_max"] = statistics.active_contacts_max;
    summary["local_iterations_max"] = statistics.local_iterations_max;
    summary["contact_time_s"] = finite_or_null(statistics.contact_time_s);
    summary["broad_phase_time_s"] = finite_or_null(statistics.broad_phase_time_s);
    nlohmann::ordered_json counts = nlohmann::ordered_json::object();
    for (int s = 0; s < kLocalStatusCount; ++s) {
      counts[std::string(to_string(static_cast<LocalStatus>(s)))] = statistics.status_counts[s];
    }
    summary["local_status_counts"] = std::move(counts);
    nlohmann::ordered_json rejected = nlohmann::ordered_json::object();
    for (int s = 0; s < kLocalStatusCount; ++s) {
      rejected[std::string(to_string(static_cast<LocalStatus>(s)))] =
          statistics.rejected_status_counts[s];
    }
    summary["rejected_status_counts"] = std::move(rejected);
    summary["pairs_offered"] = statistics.pairs_offered;
    summary["pairs_screened"] = statistics.pairs_screened;
    summary["pairs_evaluated"] = statistics.pairs_evaluated;
    summary["global_searches"] = {{"called", statistics.global_searches},
                                  {"recovered", statistics.global_search_recoveries}};
  }
  // Wall time by phase [s]: what the solve spent where (docs/harness.md).
  nlohmann::ordered_json timings = nlohmann::ordered_json::object();
  timings["beam_assembly"] = finite_or_null(result.assembly_time_s);
  if (contact_statistics != nullptr) {
    const ContactStatistics& statistics = *contact_statistics;
    timings["broad_phase"] = finite_or_null(statistics.broad_phase_time_s);
    timings["local_problems"] = finite_or_null(statistics.pair_evaluation_time_s);
    timings["contact_assembly"] =
        finite_or_null(std::max(0.0, result.contact_time_s - statistics.broad_phase_time_s -
                                         statistics.pair_evaluation_time_s));
  }
  timings["linear_solve"] = finite_or_null(result.linear_solve_time_s);
  timings["output"] = finite_or_null(output_time_s_);
  summary["timings"] = std::move(timings);
  summary["nonfinite_values_dropped"] = nonfinite_dropped_;
  if (verification_) {
    const Verification& v = *verification_;
    nlohmann::ordered_json verification;
    verification["checked"] = v.checked;
    verification["skipped"] = v.skipped;
    verification["above_tolerance"] = v.above_tolerance;
    verification["largest_disagreement"] = finite_or_null(v.largest_disagreement);
    verification["largest_disagreement_over_tolerance"] = finite_or_null(v.largest_relative);
    nlohmann::ordered_json methods = nlohmann::ordered_json::object();
    for (int m = 0; m < kCertificateMethodCount; ++m) {
      methods[std::string(to_string(static_cast<CertificateMethod>(m)))] = v.method_counts[m];
    }
    verification["methods"] = std::move(methods);
    nlohmann::ordered_json reasons = nlohmann::ordered_json::object();
    for (const auto& [reason, count] : v.skipped_reasons) reasons[reason] = count;
    verification["skipped_reasons"] = std::move(reasons);
    verification["time_s"] = finite_or_null(v.time_s);
    summary["verification"] = std::move(verification);
  }
  write_file_atomically(output_dir_ / "summary.json", summary.dump(2) + "\n");
}

void RunRecorder::set_snapshot_times(std::vector<double> times) {
  if (finished_) throw std::logic_error("RunRecorder::set_snapshot_times after finish");
  if (!std::is_sorted(times.begin(), times.end())) {
    throw std::invalid_argument("RunRecorder::set_snapshot_times: times must be ascending");
  }
  for (const double time : times) {
    if (!std::isfinite(time)) {
      throw std::invalid_argument("RunRecorder::set_snapshot_times: non-finite time");
    }
  }
  snapshot_times_ = std::move(times);
  next_snapshot_ = 0;
  snapshot_rows_.clear();
  if (snapshot_times_.empty()) return;
  create_output_folder(output_dir_ / "snapshots");
  Snapshot reference;
  for (const Node& node : scene_.model.nodes) {
    reference.positions.push_back(node.reference_position);
    reference.rotations.push_back(node.reference_rotation);
  }
  while (next_snapshot_ < snapshot_times_.size() && snapshot_times_[next_snapshot_] <= 0.0) {
    write_snapshot(reference, next_snapshot_++);
  }
}

void RunRecorder::write_due_snapshots(const Snapshot& snapshot) {
  const OutputTimer timer{output_time_s_, std::chrono::steady_clock::now()};
  while (next_snapshot_ < snapshot_times_.size()) {
    const double wanted = snapshot_times_[next_snapshot_];
    if (snapshot.time < wanted - 1e-9 * std::max(1.0, std::abs(wanted))) break;
    write_snapshot(snapshot, next_snapshot_++);
  }
}

bool RunRecorder::write_snapshot(const Snapshot& snapshot, std::size_t index) {
  const Model& model = scene_.model;
  long nonfinite = 0;
  for (const Vec3& p : snapshot.positions) nonfinite += count_nonfinite(p);
  for (const Mat3& q : snapshot.rotations) nonfinite += count_nonfinite(q);
  if (nonfinite > 0) {
    nonfinite_dropped_ += nonfinite;
    return false;
  }
  const std::vector<Vec3> surface =
      surface_points(model, scene_.output, snapshot.positions, snapshot.rotations);
  const int stations = scene_.output.surface_points_zeta + 1;
  const int around = scene_.output.surface_points_theta;
  std::string out = "kind,beam,element,station,around,x,y,z\n";
  out.reserve(surface.size() * 64);
  std::size_t point = 0;
  std::vector<int> element_in_beam(model.beams.size(), 0);
  for (const Element& element : model.elements) {
    const std::string prefix =
        "surface," + csv_text(model.beams[static_cast<std::size_t>(element.beam)].name) + "," +
        std::to_string(element_in_beam[static_cast<std::size_t>(element.beam)]++) + ",";
    for (int j = 0; j < stations; ++j) {
      for (int i = 0; i < around; ++i) {
        out += prefix + std::to_string(j) + "," + std::to_string(i);
        for (int k = 0; k < 3; ++k) {
          out += ',';
          append_number(out, surface[point][k], kVtuDigits);
        }
        out += '\n';
        ++point;
      }
    }
  }
  for (const ContactReport& contact : snapshot.contacts) {
    out += "contact," + csv_text(model.beams[static_cast<std::size_t>(contact.beam_a)].name) + "," +
           std::to_string(contact.element_a) + ",,";
    for (int k = 0; k < 3; ++k) {
      out += ',';
      append_number(out, contact.point_a[k], kVtuDigits);
    }
    out += '\n';
  }
  const std::string name = "snapshot_" + std::to_string(index) + ".csv";
  write_file_atomically(output_dir_ / "snapshots" / name, out);
  CsvRow row;
  row.integer(static_cast<long>(index))
      .number(snapshot_times_[index])
      .integer(snapshot.substep)
      .number(snapshot.time)
      .text(name);
  snapshot_rows_.push_back(row.str());
  return true;
}

bool RunRecorder::write_vtu(const Snapshot& snapshot) {
  const Model& model = scene_.model;
  const OutputSettings& output = scene_.output;

  long nonfinite = std::isfinite(snapshot.time) ? 0 : 1;
  for (const Vec3& p : snapshot.positions) nonfinite += count_nonfinite(p);
  for (const Mat3& q : snapshot.rotations) nonfinite += count_nonfinite(q);
  if (nonfinite > 0) {
    vtu_nonfinite_ += nonfinite;
    return false;
  }

  const std::vector<Vec3> surface =
      surface_points(model, output, snapshot.positions, snapshot.rotations);
  const int stations = output.surface_points_zeta + 1;
  const int around = output.surface_points_theta;
  const long surface_point_total = static_cast<long>(surface.size());
  long centerline_point_total = 0;
  for (const Beam& beam : model.beams)
    centerline_point_total += static_cast<long>(beam.nodes.size());
  const long contact_total = static_cast<long>(snapshot.contacts.size());
  const long point_total = surface_point_total + centerline_point_total + contact_total;
  const long quad_total =
      static_cast<long>(model.elements.size()) * output.surface_points_zeta * around;
  const long cell_total = quad_total + static_cast<long>(model.beams.size()) + contact_total;

  VtuDocument document;
  document.point_count = point_total;
  document.cell_count = cell_total;
  // 32-bit indices whenever they fit (a quarter less to write and compress).
  const long index_total = quad_total * 4 + centerline_point_total + contact_total;
  if (index_total < (1L << 31) && point_total < (1L << 31)) {
    document.connectivity.type = VtuType::int32;
    document.offsets.type = VtuType::int32;
  }

  VtuArray displacement{"displacement", VtuType::float64, 3, {}, {}};
  VtuArray contact_force{"contact_force", VtuType::float64, 3, {}, {}};
  VtuArray gap{"gap", VtuType::float64, 1, {}, {}};
  std::vector<double>& points = document.points.reals;
  displacement.reals.reserve(static_cast<std::size_t>(point_total) * 3);
  points.reserve(static_cast<std::size_t>(point_total) * 3);
  const auto push = [](std::vector<double>& values, const Vec3& v) {
    values.insert(values.end(), {v.x(), v.y(), v.z()});
  };
  for (long i = 0; i < surface_point_total; ++i) {
    push(displacement.reals, surface[i] - reference_surface_[i]);
    push(points, surface[i]);
  }
  for (const Beam& beam : model.beams) {
    for (int node : beam.nodes) {
      push(displacement.reals, snapshot.positions[node] - model.nodes[node].reference_position);
      push(points, snapshot.positions[node]);
    }
  }
  contact_force.reals.assign(
      static_cast<std::size_t>(surface_point_total + centerline_point_total) * 3, 0.0);
  gap.reals.assign(static_cast<std::size_t>(surface_point_total + centerline_point_total), 0.0);
  for (const ContactReport& contact : snapshot.contacts) {
    push(displacement.reals, Vec3::Zero());
    push(points, contact.point_a);
    push(contact_force.reals, contact.force_on_a);
    gap.reals.push_back(contact.gap);
  }
  document.point_data = {std::move(displacement), std::move(contact_force), std::move(gap)};

  VtuArray beam_index{"beam", VtuType::int32, 1, {}, {}};
  VtuArray kind{"kind", VtuType::uint8, 1, {}, {}};
  std::vector<std::int64_t>& connectivity = document.connectivity.integers;
  std::vector<std::int64_t>& offsets = document.offsets.integers;
  std::vector<std::int64_t>& types = document.types.integers;
  beam_index.integers.reserve(static_cast<std::size_t>(cell_total));
  connectivity.reserve(static_cast<std::size_t>(quad_total) * 4 +
                       static_cast<std::size_t>(centerline_point_total + contact_total));
  // Quads (j, i) → (j, i+1) → (j+1, i+1) → (j+1, i): first edge along θ, last along ζ,
  // so the right-hand normal (Γ,θ × Γ,ζ) points outward (docs/formulation.md (3.8)).
  std::int64_t offset = 0;
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    const long base = static_cast<long>(e) * stations * around;
    for (int j = 0; j < output.surface_points_zeta; ++j) {
      for (int i = 0; i < around; ++i) {
        const long next = (i + 1) % around;
        const long row = base + static_cast<long>(j) * around;
        connectivity.insert(connectivity.end(),
                            {row + i, row + next, row + around + next, row + around + i});
        offsets.push_back(offset += 4);
        types.push_back(kVtkQuad);
        beam_index.integers.push_back(model.elements[e].beam);
        kind.integers.push_back(kKindSurface);
      }
    }
  }
  long next_point = surface_point_total;
  for (std::size_t b = 0; b < model.beams.size(); ++b) {
    for (std::size_t k = 0; k < model.beams[b].nodes.size(); ++k)
      connectivity.push_back(next_point++);
    offsets.push_back(offset += static_cast<std::int64_t>(model.beams[b].nodes.size()));
    types.push_back(kVtkPolyLine);
    beam_index.integers.push_back(static_cast<std::int64_t>(b));
    kind.integers.push_back(kKindCenterline);
  }
  for (const ContactReport& contact : snapshot.contacts) {
    connectivity.push_back(next_point++);
    offsets.push_back(++offset);
    types.push_back(kVtkVertex);
    beam_index.integers.push_back(contact.beam_a);
    kind.integers.push_back(kKindContact);
  }
  document.cell_data = {std::move(beam_index), std::move(kind)};

  const std::string out = serialise_vtu(
      document,
      output.vtk_format == VtkFormat::ascii ? VtuEncoding::ascii : VtuEncoding::appended_zlib,
      kVtuDigits);
  const std::string name = step_file_name(snapshot.substep);
  write_file_atomically(output_dir_ / "vtk" / name, out);
  vtk_files_.push_back({snapshot.time, "vtk/" + name});
  write_pvd();
  return true;
}

RunRecorder::~RunRecorder() { stop_background(false); }

void RunRecorder::write_vtu_in_background() {
  if (vtu_writer_.joinable() || finished_ || !scene_.output.vtk) return;
  vtu_writer_ = std::thread([this] { background_loop(); });
}

void RunRecorder::output_vtu(Snapshot snapshot) {
  last_vtu_time_ = snapshot.time;
  if (!vtu_writer_.joinable()) {
    write_vtu(snapshot);
    return;
  }
  std::unique_lock<std::mutex> lock(vtu_mutex_);
  vtu_changed_.wait(lock, [this] { return vtu_queue_.size() < kQueuedVtuFiles || vtu_error_; });
  if (vtu_error_) {
    const std::exception_ptr error = vtu_error_;
    lock.unlock();
    stop_background(false);
    std::rethrow_exception(error);
  }
  vtu_queue_.push_back(std::move(snapshot));
  vtu_changed_.notify_all();
}

void RunRecorder::background_loop() {
  for (;;) {
    Snapshot snapshot;
    {
      std::unique_lock<std::mutex> lock(vtu_mutex_);
      vtu_changed_.wait(lock, [this] { return vtu_stop_ || !vtu_queue_.empty(); });
      if (vtu_queue_.empty()) return;  // stopped and drained
      snapshot = std::move(vtu_queue_.front());
    }
    try {
      write_vtu(snapshot);
    } catch (...) {
      std::lock_guard<std::mutex> lock(vtu_mutex_);
      vtu_error_ = std::current_exception();
      vtu_queue_.clear();
      vtu_changed_.notify_all();
      return;
    }
    std::lock_guard<std::mutex> lock(vtu_mutex_);
    vtu_queue_.pop_front();
    vtu_changed_.notify_all();
  }
}

void RunRecorder::stop_background(bool rethrow) {
  if (vtu_writer_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(vtu_mutex_);
      vtu_stop_ = true;
    }
    vtu_changed_.notify_all();
    vtu_writer_.join();
  }
  if (rethrow && vtu_error_) {
    const std::exception_ptr error = vtu_error_;
    vtu_error_ = nullptr;
    std::rethrow_exception(error);
  }
}

void RunRecorder::write_pvd() const {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const WrittenFile& file : vtk_files_) {
    out += "<DataSet timestep=\"";
    append_number(out, file.time, kCsvDigits);
    out += "\" group=\"\" part=\"0\" file=\"" + file.relative_path + "\"/>\n";
  }
  out += "</Collection>\n</VTKFile>\n";
  write_file_atomically(output_dir_ / "results.pvd", out);
}

}  // namespace bc
