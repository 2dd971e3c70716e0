#include "beams/static_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "beams/beam_element.hpp"
#include "beams/linear_solver.hpp"

namespace bc {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <int NumNodes>
void assemble_element(const Model& model, const ModelState& state, int element_index,
                      SystemAssembly& assembly) {
  const Element& element = model.elements[element_index];
  std::array<Vec3, NumNodes> positions;
  std::array<Vec3, NumNodes> alphas;
  std::array<int, kDofsPerNode * NumNodes> dofs;
  for (int i = 0; i < NumNodes; ++i) {
    const int node = element.nodes[i];
    positions[i] = state.position(node);
    alphas[i] = state.rodrigues_increment(node);
    for (int k = 0; k < kDofsPerNode; ++k) dofs[kDofsPerNode * i + k] = kDofsPerNode * node + k;
  }
  const SectionStiffness stiffness =
      SectionStiffness::from(model.section_of(element), model.material_of(element));
  BeamElementResult<NumNodes> result;
  beam_element_forces<NumNodes>(state.elements[element_index], stiffness, positions, alphas,
                                assembly.with_tangent(), result);
  if (assembly.with_tangent()) {
    assembly.add(dofs, result.residual, result.tangent);
  } else {
    assembly.add_residual(dofs, result.residual);
  }
}

}  // namespace

void internal::assemble_beams(const Model& model, const ModelState& state,
                              SystemAssembly& assembly) {
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    if (model.elements[e].type == ElementType::linear) {
      assemble_element<2>(model, state, static_cast<int>(e), assembly);
    } else {
      assemble_element<3>(model, state, static_cast<int>(e), assembly);
    }
  }
}

namespace {

// Nodal loads at a time: forces of fixed global direction and moments of fixed
// global axis, accumulated over the load steps (each ramped linearly).
struct NodalLoads {
  std::vector<Vec3> force, moment;
  bool any = false;
};

NodalLoads loads_at(const Model& model, double time) {
  NodalLoads loads;
  loads.force.assign(model.nodes.size(), Vec3::Zero());
  loads.moment.assign(model.nodes.size(), Vec3::Zero());
  double step_start = 0.0;
  for (const LoadStep& step : model.steps) {
    const double fraction =
        std::clamp((time - step_start) / (step.end_time - step_start), 0.0, 1.0);
    for (const NodalLoad& load : step.loads) {
      loads.force[load.node] += fraction * load.force;
      loads.moment[load.node] += fraction * load.moment;
      loads.any = true;
    }
    step_start = step.end_time;
  }
  return loads;
}

// External loads enter the residual with a minus sign. A moment M of fixed axis
// does virtual work M·Ξ(α)δα, so its generalized force is Ξ(α)ᵀM, with load
// stiffness ∂(ΞᵀM)/∂α = (M + ½ M×α)∇hᵀ + ½ h skew(M). The skew part is the
// non-conservative share of a fixed-axis moment in 3-D; the symmetric solver
// keeps the symmetric part only (exact for plane rotations about M's axis).
void assemble_loads(const NodalLoads& loads, const ModelState& state, SystemAssembly& assembly) {
  if (!loads.any) return;
  for (std::size_t node = 0; node < loads.force.size(); ++node) {
    const int base = kDofsPerNode * static_cast<int>(node);
    if (!loads.force[node].isZero(0.0)) {
      assembly.residual().segment<3>(base) -= loads.force[node];
    }
    const Vec3& moment = loads.moment[node];
    if (moment.isZero(0.0)) continue;
    const Vec3 alpha = state.rodrigues_increment(static_cast<int>(node));
    const double h = rodrigues_h(alpha);
    const Vec3 generalized = h * (moment + 0.5 * moment.cross(alpha));
    const std::array<int, 3> dofs{base + 3, base + 4, base + 5};
    const Vec3 grad_h = -0.5 * h * h * alpha;
    const Mat3 derivative = generalized / h * grad_h.transpose();
    const Mat3 stiffness = -0.5 * (derivative + derivative.transpose());
    assembly.add(dofs, -generalized, stiffness);
  }
}

// DOF constraints and prescribed increments of one load step.
struct StepConstraints {
  std::vector<char> constrained;  // per global DOF
  std::vector<int> free_index;    // global DOF → reduced index, −1 if constrained
  int free_count = 0;
  int id = 0;  // distinguishes the constraint sets of a run
};

StepConstraints constraints_of(const Model& model, const LoadStep& step) {
  StepConstraints c;
  c.constrained.assign(model.dof_count(), 0);
  for (const Support& support : model.supports) {
    for (int k = 0; k < kDofsPerNode; ++k) {
      if (support.dofs[k]) c.constrained[kDofsPerNode * support.node + k] = 1;
    }
  }
  for (const PrescribedMotion& motion : step.motions) {
    for (int k = 0; k < kDofsPerNode; ++k) {
      if (motion.dofs[k]) c.constrained[kDofsPerNode * motion.node + k] = 1;
    }
  }
  c.free_index.assign(model.dof_count(), -1);
  for (int dof = 0; dof < model.dof_count(); ++dof) {
    if (!c.constrained[dof]) c.free_index[dof] = c.free_count++;
  }
  return c;
}

// Sets the prescribed increments of a sub-step covering `fraction` of its load step.
// Returns the largest prescribed rotation angle of one node in the sub-step.
double apply_prescribed(const LoadStep& step, double fraction, ModelState& state) {
  double largest_angle = 0.0;
  for (const PrescribedMotion& motion : step.motions) {
    const int base = kDofsPerNode * motion.node;
    for (int k = 0; k < 3; ++k) {
      if (motion.dofs[k]) state.increment[base + k] = fraction * motion.displacement[k];
    }
    if (motion.dofs[3] || motion.dofs[4] || motion.dofs[5]) {
      const Vec3 rotation = fraction * motion.rotation_vector;
      largest_angle = std::max(largest_angle, rotation.norm());
      state.increment.segment<3>(base + 3) = rodrigues_from_matrix(rotation_from_vector(rotation));
    }
  }
  return largest_angle;
}

// Round-off level of the residual. Element forces are E A × strain, and a strain
// computed from node positions of size X over an element of length h carries an
// error of about ε X / h; so a residual below 16 ε E A X / h cannot be reduced
// further (X: model size, h: shortest element, ε: machine epsilon).
double roundoff_force(const Model& model, double size) {
  double stiffness = 0.0;
  for (const Beam& beam : model.beams) {
    const SuperellipseSection& section = model.sections[beam.section].section;
    const Material& material = model.materials[beam.material];
    stiffness = std::max({stiffness, material.youngs_modulus * section.area(),
                          material.shear_modulus() * section.shear_area()});
  }
  double shortest = std::numeric_limits<double>::infinity();
  for (const Element& element : model.elements) {
    const double length = (model.nodes[element.nodes[1]].reference_position -
                           model.nodes[element.nodes[0]].reference_position)
                              .norm();
    if (length > 0.0) shortest = std::min(shortest, length);
  }
  if (!std::isfinite(shortest)) shortest = size;
  return 16.0 * std::numeric_limits<double>::epsilon() * stiffness * size / shortest;
}

// (2.25b): the tangent's round-off floor is accepted as a tolerance only while it is
// at most this fraction of the largest residual entry (reactions included), so that
// an accepted iterate balances the forces to 10⁻⁵ or better; a stiffer penalty fails.
constexpr double kRoundoffFloorCap = 1e-5;

// (2.25c): a residual within τ that shrank by less than this factor since the
// previous iteration, also within τ, has reached its floor.
constexpr double kStalledResidualRatio = 0.5;

// (2.23a): the line search ends once |g(s)| ≤ this fraction of |g(0)|, or after
// this many residual evaluations.
constexpr double kLineSearchRatio = 0.5;
constexpr int kLineSearchResiduals = 6;

double model_size(const Model& model) {
  if (model.nodes.empty()) return 1.0;
  Vec3 lo = model.nodes.front().reference_position, hi = lo;
  for (const Node& node : model.nodes) {
    lo = lo.cwiseMin(node.reference_position);
    hi = hi.cwiseMax(node.reference_position);
  }
  return std::max(1.0, (hi - lo).maxCoeff());
}

struct AttemptOutcome {
  bool converged = false;
  bool nonfinite = false;      ///< failed on a NaN/Inf residual, tangent or state
  bool tunnelled = false;      ///< the contact's tunnelling guard rejected it
  int iterations = 0;          ///< linear solves
  double first_l_error = 0.0;  ///< L-error at iteration 0 (prescribed increment imposed)
  std::string failure;
};

class Solver {
 public:
  Solver(const Model& model, ModelState& state, ForceContribution* contact,
         const SolveObserver& observer)
      : model_(model),
        state_(state),
        contact_(contact),
        observer_(observer),
        assembly_(model.dof_count()),
        linear_solver_(model.solver.linear),
        size_(model_size(model)),
        roundoff_(roundoff_force(model, size_)) {}

  SolveResult run() {
    double step_start = 0.0;
    for (const LoadStep& step : model_.steps) {
      if (!run_step(step, step_start)) {
        result_.converged = false;
        return result_;
      }
      step_start = step.end_time;
    }
    result_.converged = true;
    return result_;
  }

 private:
  bool run_step(const LoadStep& step, double step_start) {
    StepConstraints constraints = constraints_of(model_, step);
    constraints.id = ++constraint_sets_;
    const double span = step.end_time - step_start;
    const double nominal = span / step.substeps;
    double dt = nominal;
    int level = 0;
    int pending_bisections = 0;
    double time = step_start;
    while (step.end_time - time > 1e-12 * span) {
      double dt_try = std::min(dt, step.end_time - time);
      if (step.end_time - (time + dt_try) < 1e-9 * span) dt_try = step.end_time - time;
      const double new_time = time + dt_try;
      if (observer_.on_attempt) observer_.on_attempt(result_.substeps, new_time, step.name);
      const AttemptOutcome outcome = attempt(step, constraints, dt_try / span, new_time);
      result_.newton_iterations += outcome.iterations;
      if (outcome.nonfinite) ++result_.nonfinite_attempts;
      if (outcome.tunnelled) ++result_.tunnelling_detected;
      if (outcome.converged) {
        paper_first_l_sum_ += outcome.first_l_error;
        ++paper_first_l_count_;
        finish_substep(constraints, new_time, outcome.iterations, pending_bisections);
        pending_bisections = 0;
        time = new_time;
        if (step.adaptive && level > 0 && outcome.iterations <= model_.solver.easy_iterations) {
          --level;
          dt *= 2.0;
        }
        continue;
      }
      if (contact_) contact_->rollback();
      state_.increment.setZero();
      if (!step.adaptive || level >= step.max_bisections) {
        std::ostringstream message;
        message << "step '" << step.name << "': sub-step from t = " << time
                << " to t = " << new_time << " failed (" << outcome.failure << ")";
        if (step.adaptive)
          message << " after " << level << " bisections";
        else
          message << "; the step is not adaptive, so it was not bisected";
        result_.failure = message.str();
        return false;
      }
      ++level;
      ++pending_bisections;
      ++result_.bisections;
      if (outcome.tunnelled) ++result_.tunnelling_bisections;
      dt *= 0.5;
    }
    return true;
  }

  void assemble(const NodalLoads& loads, bool& contact_ok) {
    const auto start = Clock::now();
    assembly_.clear(true);
    internal::assemble_beams(model_, state_, assembly_);
    assemble_loads(loads, state_, assembly_);
    result_.assembly_time_s += seconds_since(start);
    contact_ok = true;
    if (contact_) {
      const auto contact_start = Clock::now();
      contact_ok = contact_->assemble(model_, state_, assembly_);
      result_.contact_time_s += seconds_since(contact_start);
    }
  }

  AttemptOutcome attempt(const LoadStep& step, const StepConstraints& constraints, double fraction,
                         double time) {
    AttemptOutcome outcome;
    state_.increment.setZero();
    const double prescribed_angle = apply_prescribed(step, fraction, state_);
    if (prescribed_angle >= 0.9 * std::numbers::pi) {
      outcome.failure = "prescribed rotation of one sub-step reaches 0.9 pi";
      return outcome;
    }
    const NodalLoads loads = loads_at(model_, time);
    if (contact_) {
      const auto contact_start = Clock::now();
      contact_->begin_substep(model_, state_);
      result_.contact_time_s += seconds_since(contact_start);
    }
    const SolverSettings& settings = model_.solver;
    const int substep = result_.substeps + 1;
    double d_error = 0.0;
    double previous_l_error = std::numeric_limits<double>::infinity();
    bool assembled = false;  // the line search left the current state assembled
    for (int iteration = 0;; ++iteration) {
      bool contact_ok = true;
      if (!assembled) assemble(loads, contact_ok);
      if (!contact_ok) {
        outcome.failure = "a contact evaluation failed";
        if (const std::string reason = contact_->failure_reason(); !reason.empty()) {
          outcome.failure += ": " + reason;
        }
        return outcome;
      }
      const Eigen::VectorXd& residual = assembly_.residual();
      if (!residual.allFinite()) {
        outcome.nonfinite = true;
        outcome.failure = "non-finite residual";
        return outcome;
      }
      double l_error = 0.0;
      for (int dof = 0; dof < model_.dof_count(); ++dof) {
        if (!constraints.constrained[dof]) l_error = std::max(l_error, std::abs(residual[dof]));
      }
      if (observer_.on_iteration) {
        observer_.on_iteration(NewtonRecord{substep, time, iteration, l_error, d_error});
      }
      if (iteration == 0) outcome.first_l_error = l_error;
      const bool converged = settings.convergence == ConvergenceTest::paper
                                 ? paper_test(iteration, l_error, outcome.first_l_error)
                                 : strict_test(iteration, l_error, d_error, previous_l_error,
                                               residual, constraints.constrained);
      previous_l_error = l_error;
      if (converged && contact_ && !accept_state()) {
        outcome.tunnelled = contact_->crossing_detected();
        outcome.failure = "the converged state was rejected: " + contact_->failure_reason();
        return outcome;
      }
      if (converged) {
        outcome.converged = true;
        return outcome;
      }
      if (iteration >= settings.max_iterations) {
        std::ostringstream message;
        message << "no convergence in " << settings.max_iterations << " iterations (L-error "
                << l_error << ", D-error " << d_error << ")";
        outcome.failure = message.str();
        return outcome;
      }
      if (!tangent_finite()) {
        outcome.nonfinite = true;
        outcome.failure = "non-finite tangent";
        return outcome;
      }
      Eigen::VectorXd& delta = delta_;
      if (!solve_increment(constraints, delta)) {
        outcome.failure = "singular tangent";
        return outcome;
      }
      if (!delta.allFinite()) {
        outcome.nonfinite = true;
        outcome.failure = "non-finite state (Newton increment)";
        return outcome;
      }
      outcome.iterations = iteration + 1;
      d_error = delta.lpNorm<Eigen::Infinity>();
      last_delta_.setZero(model_.dof_count());
      for (int dof = 0; dof < model_.dof_count(); ++dof) {
        const int reduced = constraints.free_index[dof];
        if (reduced >= 0) {
          state_.increment[dof] += delta[reduced];
          last_delta_[dof] = delta[reduced];
        }
      }
      if (!rotations_within_step_limit()) {
        outcome.failure = "a nodal rotation increment reached 0.9 pi";
        return outcome;
      }
      assembled = settings.line_search && line_search(loads);
    }
  }

  // r(u)·Δ over the free DOFs: Δ = last_delta_ is zero on the constrained ones.
  double directional_residual() const {
    const Eigen::VectorXd& residual = assembly_.residual();
    double sum = 0.0;
    for (int dof = 0; dof < model_.dof_count(); ++dof) sum += residual[dof] * last_delta_[dof];
    return sum;
  }

  // (2.23a): the Newton step u_k + sΔ with s from regula falsi on the directional
  // residual g(s) = r(u_k + sΔ)·Δ (free DOFs), g(0) = r(u_k)·Δ = −ΔᵀKΔ. Nothing is
  // done unless g(0) < 0; s = 1 is kept if g(1) ≤ 0 or |g(1)| ≤ ½|g(0)|, otherwise
  // s is searched in the bracket of a sign change of g, at most kLineSearchResiduals
  // evaluations, each new s within the inner 80 % of its bracket. The state is left
  // at the chosen s. Called with the state at u_k + Δ and the assembly still at u_k.
  // Returns true if the assembly holds the chosen state's residual and tangent (the
  // next iteration reuses them).
  bool line_search(const NodalLoads& loads) {
    if (contact_ == nullptr) return false;
    const double g0 = directional_residual();
    if (!(g0 < 0.0)) return false;
    const std::uint64_t active_set_before = contact_->active_set();
    double s_lo = 0.0, g_lo = g0, s_hi = 1.0, g_hi = 0.0, s = 1.0;
    for (int evaluation = 0; evaluation < kLineSearchResiduals; ++evaluation) {
      bool contact_ok = true;
      assemble(loads, contact_ok);
      ++result_.line_search_residuals;
      if (!contact_ok || !assembly_.residual().allFinite()) return false;
      const double g = directional_residual();
      const bool same_active_set = s == 1.0 && contact_->active_set() == active_set_before;
      if (same_active_set || std::abs(g) <= kLineSearchRatio * std::abs(g0) ||
          (g < 0.0 && s == 1.0)) {
        --result_.line_search_residuals;  // reused by the next iteration
        if (s < 1.0) ++result_.line_search_shortened;
        return true;
      }
      if (g < 0.0) {
        s_lo = s;
        g_lo = g;
      } else {
        s_hi = s;
        g_hi = g;
      }
      const double secant = s_lo - g_lo * (s_hi - s_lo) / (g_hi - g_lo);
      const double width = s_hi - s_lo;
      const double next = std::clamp(secant, s_lo + 0.1 * width, s_lo + 0.9 * width);
      state_.increment += (next - s) * last_delta_;  // zero on the constrained DOFs
      s = next;
    }
    ++result_.line_search_shortened;
    return false;
  }

  // The contact's verdict on a state that passed the convergence test.
  bool accept_state() {
    const auto start = Clock::now();
    const bool accepted = contact_->accept(model_, state_);
    result_.contact_time_s += seconds_since(start);
    return accepted;
  }

  // (2.25): L ≤ τ and (k = 0 or D ≤ τ_D X or L ≤ 10⁻³ τ), τ from (2.24); or (2.25c):
  // L ≤ τ at this and the previous iteration and L ≥ ½ L_previous (the residual has
  // reached its floor); or (2.25b): the tangent's round-off floor τ_K (2.24b) lies
  // above τ, is at most 10⁻⁵ of the largest residual entry, and L ≤ τ_K.
  bool strict_test(int iteration, double l_error, double d_error, double previous_l_error,
                   const Eigen::VectorXd& residual, const std::vector<char>& constrained) const {
    const SolverSettings& settings = model_.solver;
    const double force_scale = residual.lpNorm<Eigen::Infinity>();
    const double tolerance = std::max(
        {settings.residual_tolerance, settings.relative_tolerance * force_scale, roundoff_});
    const bool small_increment = d_error <= settings.increment_tolerance * size_;
    if (l_error <= tolerance) {
      if (iteration == 0 || small_increment || l_error <= 1e-3 * tolerance) return true;
      const bool stalled = previous_l_error <= tolerance &&
                           l_error >= kStalledResidualRatio * previous_l_error;  // (2.25c)
      if (stalled) return true;
    }
    // (2.25b); τ_K is only computed where it could accept.
    const double floor_cap = kRoundoffFloorCap * force_scale;
    if (l_error > floor_cap) return false;
    const double floor = internal::tangent_roundoff_floor(assembly_, constrained, size_);
    return floor > tolerance && floor <= floor_cap && l_error <= floor;
  }

  // (2.25a), the paper code's test: L ≤ max(κ · mean of the first-iteration L-errors
  // of the converged sub-steps and this one, τ_ro), and for k ≥ 1 the Newton
  // increment of this iteration, ‖Δu‖∞ and ‖Δα‖∞ separately, at most κ times the
  // largest current total displacement and total rotation of a node.
  bool paper_test(int iteration, double l_error, double first_l_error) const {
    const double kappa = model_.solver.paper_tolerance;
    const double mean_first =
        (paper_first_l_sum_ + first_l_error) / static_cast<double>(paper_first_l_count_ + 1);
    if (l_error > std::max(kappa * mean_first, roundoff_)) return false;
    if (iteration == 0) return true;
    double displacement = 0.0, rotation = 0.0, step_u = 0.0, step_alpha = 0.0;
    for (int node = 0; node < static_cast<int>(model_.nodes.size()); ++node) {
      displacement = std::max(displacement, total_displacement(model_, state_, node).norm());
      const Vec3 alpha = state_.rodrigues_increment(node);
      const double angle = 2.0 * std::atan(0.5 * alpha.norm());
      rotation = std::max(rotation, state_.rotation_total[node].norm() + angle);
      step_u =
          std::max(step_u, last_delta_.segment(kDofsPerNode * node, 3).lpNorm<Eigen::Infinity>());
      step_alpha = std::max(
          step_alpha, last_delta_.segment(kDofsPerNode * node + 3, 3).lpNorm<Eigen::Infinity>());
    }
    // An increment at round-off level passes even where the total is zero (a field
    // that does not move, such as the rotations of a pure translation).
    const double noise = 64.0 * std::numeric_limits<double>::epsilon();
    return step_u <= std::max(kappa * displacement, noise * size_) &&
           step_alpha <= std::max(kappa * rotation, noise);
  }

  bool tangent_finite() const {
    const auto& triplets = assembly_.triplets();
    return std::all_of(triplets.begin(), triplets.end(),
                       [](const auto& t) { return std::isfinite(t.value()); });
  }

  bool rotations_within_step_limit() const {
    const double limit = 2.0 * std::tan(0.45 * std::numbers::pi);
    for (std::size_t node = 0; node < model_.nodes.size(); ++node) {
      if (state_.rodrigues_increment(static_cast<int>(node)).norm() > limit) return false;
    }
    return true;
  }

  bool solve_increment(const StepConstraints& constraints, Eigen::VectorXd& delta) {
    const auto start = Clock::now();
    // The reduced tangent's lower triangle, scattered into the pattern kept since
    // the last change of the assembled entries or of the constraints.
    reduced_.assemble(assembly_.triplets(), constraints.free_index, constraints.free_count,
                      constraints.id);
    rhs_.resize(constraints.free_count);
    for (int dof = 0; dof < model_.dof_count(); ++dof) {
      const int r = constraints.free_index[dof];
      if (r >= 0) rhs_[r] = -assembly_.residual()[dof];
    }
    const bool ok = linear_solver_.factorize(reduced_.matrix(), reduced_.pattern_version()) &&
                    linear_solver_.solve(rhs_, delta);
    result_.linear_solve_time_s += seconds_since(start);
    result_.linear_solver = linear_solver_.statistics();
    return ok;
  }

  void finish_substep(const StepConstraints& constraints, double time, int iterations,
                      int bisections) {
    std::vector<NodeReaction> reactions(model_.nodes.size());
    const Eigen::VectorXd& residual = assembly_.residual();
    for (std::size_t node = 0; node < model_.nodes.size(); ++node) {
      const int base = kDofsPerNode * static_cast<int>(node);
      for (int k = 0; k < 3; ++k) {
        if (constraints.constrained[base + k]) reactions[node].force[k] = residual[base + k];
      }
      bool any_rotation = false;
      Vec3 generalized = Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        if (constraints.constrained[base + 3 + k]) {
          generalized[k] = residual[base + 3 + k];
          any_rotation = true;
        }
      }
      if (any_rotation) {
        const Mat3 xi = rodrigues_xi(state_.rodrigues_increment(static_cast<int>(node)));
        reactions[node].moment = xi.transpose().lu().solve(generalized);
      }
    }
    if (contact_) contact_->commit(model_, state_);
    commit_state(model_, state_);
    ++result_.substeps;
    result_.final_time = time;
    if (observer_.on_substep) {
      observer_.on_substep(SubstepRecord{result_.substeps, time, iterations, true, bisections},
                           state_, reactions);
    }
  }

  const Model& model_;
  ModelState& state_;
  ForceContribution* contact_;
  const SolveObserver& observer_;
  SystemAssembly assembly_;
  SymmetricLinearSolver linear_solver_;
  ReducedTangent reduced_;
  Eigen::VectorXd rhs_, delta_;  ///< kept between iterations (no allocation per solve)
  int constraint_sets_ = 0;
  double paper_first_l_sum_ = 0.0;  ///< Σ first-iteration L-errors of converged sub-steps
  int paper_first_l_count_ = 0;
  Eigen::VectorXd last_delta_;  ///< the last Newton increment, all DOFs (0 on supports)
  double size_;
  double roundoff_;
  SolveResult result_;
};

}  // namespace

namespace internal {

double tangent_roundoff_floor(const SystemAssembly& assembly, const std::vector<char>& constrained,
                              double size) {
  std::vector<double> row_sums(static_cast<std::size_t>(assembly.dof_count()), 0.0);
  for (const auto& entry : assembly.triplets()) {
    const double scale = entry.col() % kDofsPerNode < 3 ? size : 1.0;
    row_sums[static_cast<std::size_t>(entry.row())] += std::abs(entry.value()) * scale;
  }
  double largest = 0.0;
  for (std::size_t dof = 0; dof < row_sums.size(); ++dof) {
    if (dof < constrained.size() && constrained[dof]) continue;
    largest = std::max(largest, row_sums[dof]);
  }
  return std::numeric_limits<double>::epsilon() * largest;
}

}  // namespace internal

SolveResult solve_static(const Model& model, ModelState& state, ForceContribution* contact,
                         const SolveObserver& observer) {
  Solver solver(model, state, contact, observer);
  return solver.run();
}

}  // namespace bc
