// The run recorder: writes what one solve of a scene produced into an output
// directory (docs/architecture.md "The data's way through a run", "recorder"): the
// Newton log, the sub-step table, the monitored nodes, the active contacts, a
// summary, and VTK files of the beam surfaces (docs/formulation.md (3.6)) for ParaView.
//
// Files written in `output_dir` (created by the constructor):
//   summary.json   (schema: docs/schemas/summary.schema.json) schema_version,
//                  program {name, version, git_commit, build_type, compiler,
//                  sanitizers}, machine {cpu_model, cores, os}, scene, formulation (string, or null
//                  for "none"), converged, substeps, bisections, newton_iterations, wall_time_s
//                  (solve including output), output_time_s (spent writing VTU files during the
//                  run), solve_time_s (wall − output), final_time, failure (empty when converged),
//                  assembly_time_s, linear_solve_time_s, iterations_per_substep_max,
//                  iterations_per_substep_mean (0 without sub-steps), nonfinite_values_dropped;
//                  with contact statistics also max_penetration, active_contacts_max,
//                  local_iterations_max, contact_time_s, broad_phase_time_s, local_status_counts
//                  {status: count}; with enable_verification also verification {checked,
//                  skipped, above_tolerance, largest_disagreement,
//                  largest_disagreement_over_tolerance, methods, skipped_reasons, time_s}.
//   newton.csv     substep,time,iteration,l_error,d_error             (one row per iteration)
//   steps.csv      substep,time,iterations,converged,bisections        (converged: 1 or 0)
//   monitors.csv   time, then per monitor M: M.ux..M.uz (x⁰ − X [m]), M.rx..M.rz (total
//                  rotation vector [rad]), M.fx..M.fz (reaction force [N]), M.mx..M.mz
//                  (reaction moment [N m]); a row of zeros at time 0, then one per sub-step.
//   contacts.csv   substep,time,beam_a,element_a,beam_b,element_b,point,zeta_a,theta_a,zeta_b,
//                  theta_b,gap,fx,fy,fz,x,y,z,status,local_iterations,verified_gap,
//                  verify_disagreement,verify_tolerance,verify_method   (only with a
//                  formulation; one row per active contact point: beams by name, elements by
//                  index within the beam, `point` its index within the element pair, ζ the
//                  convective (centerline) coordinate on each element, θ around the section
//                  (empty for centerline formulations), force on beam A, x,y,z the contact
//                  point on A; the four verify columns only with enable_verification,
//                  blank otherwise and for a skipped certificate except verify_method
//                  "skipped")
//   vtk/step_<k:05>.vtu and results.pvd (only when scene.output.vtk): see write_vtu below.
//   snapshots/snapshot_<k>.csv, snapshots/index.csv (only with set_snapshot_times): the
//                  beam surfaces at requested times for pictures, the points of the VTU
//                  tessellation (same order, see write_vtu (a)) and the contact points:
//                  kind,beam,element,station,around,x,y,z (kind "surface" with station j
//                  and around i, or "contact": beam_a, element_a, point_a, station and
//                  around empty); index.csv: snapshot,requested_time,substep,time,file.
//
// Numbers in CSV files are written with 15 significant digits, in VTU files with 10.
//
// Robustness:
//   * Every file is written under "<name>.tmp" in its final directory and then renamed,
//     so an interrupted run never leaves a half-written file under its final name.
//   * No NaN or Inf is ever written. A CSV row containing a non-finite number is not
//     written at all; a VTU file whose node positions or rotations are non-finite is not
//     written (nor listed in results.pvd); a contact with a non-finite value is left out
//     of both contacts.csv and the VTU (counted once); a non-finite summary number is
//     written as null. Each such omission adds the number of non-finite values it held
//     to summary.json's "nonfinite_values_dropped" (one NaN reaching one output counts 1;
//     a NaN node position counts once for monitors.csv, if monitored, and once for the VTU).
//   * Errors of use (a state or reaction vector whose size does not match the model,
//     a contact naming a beam that does not exist, recording after finish) throw
//     std::invalid_argument or std::logic_error; an I/O failure throws OutputError
//     (output_files.hpp) naming the file.
//
// Buffering: CSV rows are kept in memory and written by finish(); VTU files and
// results.pvd are written as the sub-steps come.
#pragma once

#include <array>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "beams/model.hpp"
#include "beams/model_state.hpp"
#include "beams/static_solver.hpp"
#include "benchmarks/harness/scene.hpp"
#include "formulations/contact_formulation.hpp"
#include "formulations/search/contact_certificate.hpp"

namespace bc {

/// Version of the layout of summary.json; raised whenever a field changes meaning
/// or is removed (adding a field keeps it).
inline constexpr int kSummarySchemaVersion = 1;

class RunRecorder {
 public:
  /// @param scene        the scene being solved; copied, so it need not outlive the recorder
  /// @param output_dir   created (with parents) if missing; files in it are overwritten
  /// @param formulation  name of the contact formulation, "none" without contact
  /// Writes vtk/step_00000.vtu (reference configuration) and results.pvd when VTK output
  /// is on. Throws std::invalid_argument on scene.output.vtk_every < 1,
  /// surface_points_zeta < 1 or surface_points_theta < 3.
  RunRecorder(const Scene& scene, std::filesystem::path output_dir, std::string formulation);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Write the VTU files of later sub-steps on a background thread (tessellation,
  /// compression and writing overlap the solve; at most kQueuedVtuFiles wait), so
  /// output costs the solve only what it cannot overlap. finish() waits for them; an
  /// error of the writer is thrown by the next call. Off by default (files then
  /// exist when record_substep returns).
  void write_vtu_in_background();
  static constexpr std::size_t kQueuedVtuFiles = 4;

  /// One Newton iteration (any attempt, converged or not).
  void record_iteration(const NewtonRecord& record);

  /// One converged sub-step with its committed state (increment zero), the reaction
  /// per node (size = node count) and the active contacts.
  /// With verification enabled, `certificates` holds one certificate per contact
  /// (same order); otherwise it must be null.
  void record_substep(const SubstepRecord& record, const ModelState& committed_state,
                      const std::vector<NodeReaction>& reactions,
                      const std::vector<ContactReport>& contacts,
                      const std::vector<ContactCertificate>* certificates = nullptr);

  /// Record certificates of the contacts (`beamcontact run --verify`): contacts.csv's
  /// verified_gap, verify_disagreement, verify_method and summary.json's
  /// "verification". Call before the first sub-step.
  void enable_verification() { verification_ = Verification{}; }
  /// Time spent certifying, for summary.json's verification.time_s [s].
  void add_verification_time(double seconds) {
    if (verification_) verification_->time_s += seconds;
  }

  /// Write the last sub-step's VTU if it was skipped by vtk_every, the CSV files and
  /// summary.json. `contact_statistics` is null without contact. Call once.
  void finish(const SolveResult& result, const ContactStatistics* contact_statistics,
              double wall_time_s);

  /// Write surface snapshots (snapshots/) at the first converged sub-step at or after
  /// each of `times` (ascending); a time ≤ 0 is the reference configuration, written now.
  void set_snapshot_times(std::vector<double> times);

  /// The settings the contact formulation runs with, for summary.json.
  void set_contact_settings(std::vector<std::pair<std::string, std::string>> used) {
    contact_settings_ = std::move(used);
  }

  const std::filesystem::path& output_dir() const { return output_dir_; }
  /// Non-finite values dropped so far (see the file comment); with the background
  /// writer, those of its VTU files are counted from finish() on.
  long nonfinite_values_dropped() const {
    return nonfinite_dropped_ + (vtu_writer_.joinable() ? 0 : vtu_nonfinite_);
  }

 private:
  /// Geometry of one written (or pending) sub-step.
  struct Snapshot {
    int substep = 0;
    double time = 0.0;
    std::vector<Vec3> positions;
    std::vector<Mat3> rotations;
    std::vector<ContactReport> contacts;
  };

  /// vtk/step_<k:05>.vtu, VTK XML UnstructuredGrid (ASCII), points in this order:
  ///   (a) beam surfaces: per element (model order), surface_points_zeta + 1 stations
  ///       ζ_j = −1 + 2j/Z between its end nodes, each with surface_points_theta points
  ///       θ_i = 2πi/T: Γ = N1 x_A + N2 x_B + (N1 Q_A + N2 Q_B) c(θ_i); VTK_QUAD cells
  ///       (Z·T per element) ordered so that their normals point outward;
  ///   (b) centerlines: per beam, its nodes in order, one VTK_POLY_LINE;
  ///   (c) contacts: point_a of each contact, one VTK_VERTEX each.
  /// Point data: "displacement" (surface: Γ − Γ_reference; centerline: x⁰ − X; contact: 0),
  /// "contact_force" (force on A at contact points, else 0), "gap" (at contact points,
  /// else 0). Cell data: "beam" (index; beam_a for contacts), "kind" (0 surface,
  /// 1 centerline, 2 contact). Returns false (and counts) when the geometry is non-finite.
  bool write_vtu(const Snapshot& snapshot);
  /// write_vtu now, or queued for the background writer.
  void output_vtu(Snapshot snapshot);
  void background_loop();
  void stop_background(bool rethrow);
  void write_pvd() const;
  void record_certificate(const ContactCertificate& certificate);
  /// snapshots/snapshot_<k>.csv for the k-th requested time; false if non-finite.
  bool write_snapshot(const Snapshot& snapshot, std::size_t index);
  void write_due_snapshots(const Snapshot& snapshot);

  /// Totals of the certificates (docs/harness.md "Verification").
  struct Verification {
    long checked = 0;
    long skipped = 0;
    long above_tolerance = 0;
    double largest_disagreement = 0.0;
    double largest_relative = 0.0;  ///< largest disagreement / tolerance
    std::array<long, kCertificateMethodCount> method_counts{};
    std::map<std::string, long> skipped_reasons;
    double time_s = 0.0;
  };
  std::optional<Verification> verification_;

  Scene scene_;
  std::filesystem::path output_dir_;
  std::optional<std::string> formulation_;  ///< empty for "none"

  std::vector<Vec3> reference_surface_;  ///< Γ of the reference configuration, VTU order

  std::vector<std::string> newton_rows_, step_rows_, monitor_rows_, contact_rows_;
  std::vector<int> iterations_per_substep_;
  struct WrittenFile {
    double time;
    std::string relative_path;
  };
  std::vector<WrittenFile> vtk_files_;
  std::optional<Snapshot> pending_last_;  ///< last sub-step, when vtk_every skipped it
  long nonfinite_dropped_ = 0;
  std::vector<std::pair<std::string, std::string>> contact_settings_;
  bool finished_ = false;
  double output_time_s_ = 0.0;
  std::vector<double> snapshot_times_;
  std::size_t next_snapshot_ = 0;
  std::vector<std::string> snapshot_rows_;  ///< rows of snapshots/index.csv

  // Background VTU writer: while it runs, only it touches vtk_files_, the pvd and
  // vtu_nonfinite_; the queue and the flags are guarded by the mutex.
  std::thread vtu_writer_;
  std::mutex vtu_mutex_;
  std::condition_variable vtu_changed_;
  std::deque<Snapshot> vtu_queue_;
  bool vtu_stop_ = false;
  std::exception_ptr vtu_error_;
  long vtu_nonfinite_ = 0;      ///< non-finite values the VTU writer dropped
  double last_vtu_time_ = 0.0;  ///< time of the last file written or queued
};

}  // namespace bc
