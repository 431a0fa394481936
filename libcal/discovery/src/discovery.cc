// The discovery loop (discovery.h; docs/discovery.md "The loop").
#include "robocal/discovery.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <set>

#include "robocal/adjustment_problem.h"
#include "robocal/f_distribution.h"
#include "robocal/parameter_blocks.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {


std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

struct Scored {
  std::unique_ptr<ScoreTester> tester;
  std::vector<CandidateResult> candidates;
  std::vector<EquivalenceClass> classes;
  double sigma0 = 0.0;
  int redundancy = 0;
};

std::string SeparatedBy(const Candidate& a, const Candidate& b) {
  const bool joint_a = a.variable.rfind("joint", 0) == 0, joint_b = b.variable.rfind("joint", 0) == 0;
  if (joint_a && joint_b) {
    return "poses that move the joints over wider, independent ranges, or a payload change "
           "(separates elasticity from angle-periodic errors)";
  }
  if (!joint_a && !joint_b) return "other plate tilts and points over the whole image";
  return "random pose order, other plate tilts and points over the whole image";
}

StatusOr<Scored> ScoreAll(const CalibrationProblemInput& fit, const SystemState& state,
                          const Eigen::Vector2d& image_centre_px, int num_threads) {
  SystemState all = state;
  Status enabled = EnableEffectLibrary(image_centre_px, &all, fit.HandEyeOnly());
  if (!enabled.ok()) return enabled;
  CalibrationProblemInput input = fit;
  input.start = all;
  AdjustmentProblem problem(&all);
  Status status = problem.SetEstimated(fit.estimated);
  if (!status.ok()) return status;
  std::vector<std::string> notes;
  status = AddReprojectionTerms(input, &problem, &notes);
  if (!status.ok()) return status;
  status = problem.Finalize();
  if (!status.ok()) return status;
  const Linearization lin = problem.Linearize(num_threads, true);
  Scored scored;
  scored.redundancy = problem.Redundancy();
  scored.tester = std::make_unique<ScoreTester>(lin, problem.ParameterNames(), scored.redundancy);
  scored.sigma0 = std::sqrt(scored.tester->Sigma0Squared());
  const auto ranges = ParameterRangesOf(&all);
  const std::set<std::string> estimated(fit.estimated.begin(), fit.estimated.end());
  std::vector<double> p;
  for (const Candidate& candidate : LibraryCandidates(all, fit.estimated, fit.HandEyeOnly())) {
    bool in_model = false;
    for (const std::string& name : candidate.parameters) in_model |= estimated.count(name) != 0;
    if (in_model) continue;
    CandidateResult result;
    result.candidate = candidate;
    result.test = scored.tester->Test(candidate.parameters);
    for (size_t k = 0; k < candidate.parameters.size(); ++k) {
      const auto range = ranges.find(candidate.parameters[k]);
      if (range == ranges.end()) continue;
      const double value = GetNamedValue(candidate.parameters[k], all).value() +
                           result.test.estimates(static_cast<int>(k));
      result.in_range &= value >= range->second.first && value <= range->second.second;
    }
    scored.candidates.push_back(std::move(result));
    p.push_back(scored.candidates.back().test.identifiable() ? scored.candidates.back().test.p_value
                                                             : 1.0);
  }
  AssignHolmAdjusted(&scored.candidates);
  // Equivalence classes among the identifiable named candidates (union-find).
  std::vector<size_t> named;
  for (size_t i = 0; i < scored.candidates.size(); ++i) {
    const CandidateResult& c = scored.candidates[i];
    if (c.test.identifiable() && !c.candidate.generic) named.push_back(i);
  }
  std::vector<size_t> parent(scored.candidates.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const std::function<size_t(size_t)> root = [&](size_t i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  std::map<std::pair<size_t, size_t>, double> correlation;
  for (size_t a = 0; a < named.size(); ++a) {
    for (size_t b = a + 1; b < named.size(); ++b) {
      const double rho = scored.tester->SignatureCorrelation(
          scored.candidates[named[a]].candidate.parameters,
          scored.candidates[named[b]].candidate.parameters);
      for (const auto& [self, other] : {std::pair(named[a], named[b]), std::pair(named[b], named[a])}) {
        CandidateResult& c = scored.candidates[self];
        if (rho > c.nearest_correlation) {
          c.nearest_correlation = rho;
          c.nearest = scored.candidates[other].candidate.name;
        }
      }
      if (rho > kClassCorrelation) {
        parent[root(named[a])] = root(named[b]);
        correlation[{named[a], named[b]}] = rho;
      }
    }
  }
  std::map<size_t, int> class_of_root;
  for (size_t i : named) {
    const size_t r = root(i);
    bool alone = true;
    for (size_t j : named) alone &= j == i || root(j) != r;
    if (alone) continue;
    auto it = class_of_root.find(r);
    if (it == class_of_root.end()) {
      it = class_of_root.emplace(r, static_cast<int>(scored.classes.size())).first;
      scored.classes.emplace_back();
    }
    scored.candidates[i].equivalence_class = it->second;
    scored.classes[static_cast<size_t>(it->second)].members.push_back(scored.candidates[i].candidate.name);
  }
  for (const auto& [pair, rho] : correlation) {
    EquivalenceClass& cls =
        scored.classes[static_cast<size_t>(scored.candidates[pair.first].equivalence_class)];
    cls.max_correlation = std::max(cls.max_correlation, rho);
    if (cls.separated_by.empty()) {
      cls.separated_by = SeparatedBy(scored.candidates[pair.first].candidate,
                                     scored.candidates[pair.second].candidate);
    }
  }
  return scored;
}

// Gruen's test of the estimated parameters of `result` by name.
const ParameterEstimate* FindEstimate(const CalibrationResult& result, const std::string& name) {
  for (const ParameterEstimate& p : result.parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

double RmsOf(const CalibrationResult& result) { return result.rms_px; }

// A built-in parameter that may be proposed for fixing at 0: joint offsets,
// distortion terms and extensions (0 = no effect), never poses or c, s, c_x, c_y.
bool FixableAtZero(const std::string& name) {
  ParameterName parsed;
  if (!ParseParameterName(name, &parsed)) return false;
  if (parsed.kind == "joint") return true;
  if (parsed.kind == "camera") {
    static const std::set<std::string> distortion = {"kappa", "K1", "K2", "K3", "P1", "P2"};
    return distortion.count(parsed.component) != 0;
  }
  return parsed.kind != "hand_eye" && parsed.kind != "world_base";
}

}  // namespace

bool DiscoveryLoopOptions::IsValid(std::string* error) const {
  if (!(alpha > 0.0 && alpha < 0.5)) {
    *error = "alpha must be in (0, 0.5)";
    return false;
  }
  if (!(min_separability >= 0.0 && min_separability <= 1.0)) {
    *error = "min_separability must be in [0, 1]";
    return false;
  }
  if (max_iterations < 0 || max_iterations > 50) {
    *error = "max_iterations must be in 0..50";
    return false;
  }
  return true;
}

bool DiscoveryOptions::IsValid(std::string* error) const {
  return DiscoveryLoopOptions::IsValid(error) && calibration.IsValid(error);
}

StatusOr<Eigen::VectorXd> PredictionResiduals(const CalibrationProblemInput& like,
                                              const std::vector<CaptureObservations>& captures,
                                              const SystemState& state) {
  if (captures.empty()) return Eigen::VectorXd();
  SystemState copy = state;
  CalibrationProblemInput input = like;
  input.start = copy;
  input.captures = captures;
  input.estimated.clear();
  AdjustmentProblem problem(&copy);
  std::vector<std::string> notes;
  Status status = AddReprojectionTerms(input, &problem, &notes);
  if (!status.ok()) return status;
  status = problem.Finalize();
  if (!status.ok()) return status;
  const Linearization lin = problem.Linearize(1, false);
  if (problem.NumObservationRows() == 0) return Status::Error("no held-out point projects into the camera");
  Eigen::VectorXd residuals(problem.NumObservationRows());
  int row = 0;
  for (const Eigen::VectorXd& term : lin.residuals) {
    residuals.segment(row, term.size()) = term;
    row += static_cast<int>(term.size());
  }
  return residuals;
}

HoldoutComparison CompareHoldout(const Eigen::VectorXd& before, const Eigen::VectorXd& after,
                                 double sigma0) {
  HoldoutComparison comparison;
  const double points = 0.5 * static_cast<double>(before.size());
  comparison.rms_before_px = points > 0 ? std::sqrt(before.squaredNorm() / points) : 0.0;
  comparison.rms_after_px =
      after.size() > 0 ? std::sqrt(after.squaredNorm() / (0.5 * static_cast<double>(after.size()))) : 0.0;
  if (before.size() == 0 || after.size() != before.size() || !(sigma0 > 0.0)) {
    // Different points project (or nothing held out): the plain comparison.
    comparison.worse = before.size() > 0 && !(comparison.rms_after_px < comparison.rms_before_px);
    comparison.z = comparison.worse ? std::numeric_limits<double>::infinity() : 0.0;
    comparison.p = comparison.worse ? 0.0 : 1.0;
    return comparison;
  }
  const double rise = after.squaredNorm() - before.squaredNorm();
  const double change = (after - before).norm();
  comparison.z = change > 0.0 ? rise / (2.0 * sigma0 * change) : 0.0;
  comparison.p = 0.5 * std::erfc(comparison.z / std::sqrt(2.0));
  return comparison;
}

// RMS = sqrt(|e|^2 / n_points), e the whitened residuals of PredictionResiduals.
StatusOr<double> PredictionRms(const CalibrationProblemInput& like,
                               const std::vector<CaptureObservations>& captures,
                               const SystemState& state) {
  StatusOr<Eigen::VectorXd> residuals = PredictionResiduals(like, captures, state);
  if (!residuals.ok()) return residuals.status();
  if (residuals->size() == 0) return 0.0;
  return std::sqrt(residuals->squaredNorm() / (0.5 * static_cast<double>(residuals->size())));
}

std::vector<std::string> NamedMembers(const std::string& answer) {
  std::vector<std::string> members;
  const std::string separator = kClassMemberSeparator;
  size_t begin = 0;
  while (true) {
    const size_t end = answer.find(separator, begin);
    members.push_back(answer.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) break;
    begin = end + separator.size();
  }
  return members;
}

void AssignHolmAdjusted(std::vector<CandidateResult>* candidates) {
  std::vector<double> family;
  for (const CandidateResult& c : *candidates) {
    if (c.test.identifiable()) family.push_back(c.test.p_value);
  }
  const std::vector<double> holm = HolmAdjusted(family);
  size_t k = 0;
  for (CandidateResult& c : *candidates) {
    if (c.test.identifiable()) c.p_holm = holm[k++];
  }
}

StatusOr<std::vector<CandidateResult>> ScoreCandidates(const CalibrationProblemInput& fit,
                                                       const SystemState& state,
                                                       const Eigen::Vector2d& image_centre_px,
                                                       int num_threads, double* sigma0,
                                                       std::vector<EquivalenceClass>* classes) {
  StatusOr<Scored> scored = ScoreAll(fit, state, image_centre_px, num_threads);
  if (!scored.ok()) return scored.status();
  if (sigma0 != nullptr) *sigma0 = scored->sigma0;
  if (classes != nullptr) *classes = scored->classes;
  return std::move(scored->candidates);
}

StatusOr<DiscoveryReport> DiscoverModelGaps(const CalibrationProblemInput& fit,
                                            const std::vector<CaptureObservations>& holdout,
                                            const Eigen::Vector2d& image_centre_px,
                                            const DiscoveryOptions& options,
                                            const DiscoveryProgress& progress) {
  const auto started = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) return Status::Error("discovery options: " + error);
  Status registered = RegisterEffectLibrary();
  if (!registered.ok()) return registered;
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  DiscoveryReport report;
  // The current model: its state (x^ and the enabled extensions), estimated set, fit.
  CalibrationProblemInput model = fit;
  StatusOr<CalibrationResult> current = Calibrate(model, options.calibration);
  if (!current.ok()) return Status::Error("baseline fit: " + current.message());
  model.start = current->state;
  StatusOr<Eigen::VectorXd> holdout_residuals = PredictionResiduals(model, holdout, current->state);
  if (!holdout_residuals.ok()) return holdout_residuals.status();
  StatusOr<double> holdout_rms =
      CompareHoldout(*holdout_residuals, *holdout_residuals, current->sigma0).rms_before_px;
  report.rms_fit_baseline_px = RmsOf(*current);
  report.diagnostics_baseline = ResidualDiagnostics(model, *current, image_centre_px);
  report.rms_holdout_baseline_px = *holdout_rms;
  say(Format("baseline: sigma0 %.4f px, RMS fit %.4f px, held-out %.4f px", current->sigma0,
             current->rms_px, *holdout_rms));
  if (fit.HandEyeOnly()) {
    report.notes.push_back(
        "hand-eye-only dataset (flange poses, no joint readings): the candidates of the joints "
        "and the kinematic parameters (elastic, cyclic, scale, drift) are left out; the camera, "
        "target and sensor candidates are tested");
    say("  " + report.notes.back());
  }
  std::set<std::string> excluded;  // candidates refused by held-out RMS
  report.stop_reason = "iteration limit reached";
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    StatusOr<Scored> scored = ScoreAll(model, model.start, image_centre_px, options.num_threads);
    if (!scored.ok()) return scored.status();
    DiscoveryIteration step;
    step.index = iteration;
    step.sigma0 = scored->sigma0;
    step.rms_fit_px = current->rms_px;
    step.rms_holdout_px = *holdout_rms;
    step.candidates = scored->candidates;
    step.classes = scored->classes;
    for (const CandidateResult& c : step.candidates) {
      if (!c.test.identifiable() && iteration == 0) report.unidentifiable.push_back(c.candidate.name);
    }
    // Eligible named candidates, best first.
    std::vector<const CandidateResult*> eligible;
    for (const CandidateResult& c : step.candidates) {
      if (c.candidate.generic || !c.test.identifiable() || excluded.count(c.candidate.name)) continue;
      if (c.p_holm < options.alpha && c.test.separability >= options.min_separability && c.in_range) {
        eligible.push_back(&c);
      }
    }
    std::sort(eligible.begin(), eligible.end(), [](const CandidateResult* a, const CandidateResult* b) {
      if (a->test.p_value != b->test.p_value) return a->test.p_value < b->test.p_value;
      return a->test.T / a->test.q > b->test.T / b->test.q;
    });
    const CandidateResult* winner = nullptr;
    std::set<std::string> unexplained_variables;
    // p of the increment of generic basis g over candidate c (F test with
    // sigma^2 of the model with both); 1 when it adds no direction.
    const auto increment = [&](const CandidateResult& c, const CandidateResult& g, double* F_out) {
      std::vector<std::string> both = c.candidate.parameters;
      both.insert(both.end(), g.candidate.parameters.begin(), g.candidate.parameters.end());
      const ScoreTest joint = scored->tester->Test(both);
      const int q = joint.q - c.test.q;
      const double omega = scored->sigma0 * scored->sigma0 * scored->redundancy;
      const int dof = scored->redundancy - joint.q;
      if (q <= 0 || dof <= 0) return 1.0;
      const double sigma2 = (omega - joint.predicted_drop) / dof;
      const double F = (joint.predicted_drop - c.test.predicted_drop) / q / sigma2;
      *F_out = F;
      return FDistributionUpperTail(F, q, dof);
    };
    // The strongest generic structure of this iteration (significant after Holm).
    const CandidateResult* strongest = nullptr;
    for (const CandidateResult& g : step.candidates) {
      if (!g.candidate.generic || !g.test.identifiable() || g.p_holm >= options.alpha) continue;
      if (strongest == nullptr || g.test.p_value < strongest->test.p_value ||
          (g.test.p_value == strongest->test.p_value &&
           g.test.T / g.test.q > strongest->test.T / strongest->test.q)) {
        strongest = &g;
      }
    }
    for (const CandidateResult* c : eligible) {
      if (unexplained_variables.count(c->candidate.variable)) continue;
      // Does it explain the structure along its own variable?
      const CandidateResult* generic = nullptr;
      for (const CandidateResult& g : step.candidates) {
        if (g.candidate.generic && g.candidate.variable == c->candidate.variable) generic = &g;
      }
      double F = 0.0;
      if (generic != nullptr && generic->test.identifiable()) {
        const double p = increment(*c, *generic, &F);
        if (p < options.alpha) {
          unexplained_variables.insert(c->candidate.variable);
          report.unexplained.push_back(
              {"unexplained." + c->candidate.variable, iteration, generic->test.T, generic->p_holm,
               c->candidate.name + " is significant but leaves structure along " +
                   c->candidate.variable + Format(" (increment F = %.1f, p = %.2g)", F, p)});
          say("  " + c->candidate.name + " does not explain the structure along " +
              c->candidate.variable + ": unexplained." + c->candidate.variable);
          continue;
        }
      }
      // And the strongest structure of any variable? If not, another candidate
      // (or unexplained.<that variable>) comes first; this one may come later.
      if (strongest != nullptr && strongest != generic && increment(*c, *strongest, &F) < options.alpha) {
        continue;
      }
      winner = c;
      break;
    }
    if (winner == nullptr) {
      // Generic structure without a name.
      for (const CandidateResult& g : step.candidates) {
        if (!g.candidate.generic || g.p_holm >= options.alpha) continue;
        if (unexplained_variables.count(g.candidate.variable)) continue;
        report.unexplained.push_back({g.candidate.name, iteration, g.test.T, g.p_holm,
                                      "significant structure that no named effect explains"});
        say("  " + g.candidate.name + Format(": T = %.1f, p_holm = %.2g", g.test.T, g.p_holm));
      }
      step.decision = "no named candidate is significant, separable and in range";
      report.stop_reason = "no named candidate significant after Holm correction";
      report.iterations.push_back(std::move(step));
      break;
    }
    // Add it and refit.
    CalibrationProblemInput extended = model;
    const ParameterBlockKind* kind = ParameterBlockRegistry::Global().Find(winner->candidate.kind);
    if (kind != nullptr) {
      SystemState all = extended.start;
      Status enable = EnableEffectLibrary(image_centre_px, &all, extended.HandEyeOnly());
      if (!enable.ok()) return enable;
      if (!extended.start.extensions.count(winner->candidate.kind)) {
        extended.start.extensions[winner->candidate.kind] = all.extensions.at(winner->candidate.kind);
      }
    }
    for (const std::string& name : winner->candidate.parameters) extended.estimated.push_back(name);
    // Canonical order of the estimated set.
    std::vector<std::string> ordered;
    for (const NamedValue& value : FlattenState(extended.start)) {
      if (std::find(extended.estimated.begin(), extended.estimated.end(), value.name) !=
          extended.estimated.end()) {
        ordered.push_back(value.name);
      }
    }
    extended.estimated = ordered;
    StatusOr<CalibrationResult> refit = Calibrate(extended, options.calibration);
    step.winner = winner->candidate.name;
    if (!refit.ok()) {
      step.decision = "refit with " + winner->candidate.name + " failed: " + refit.message();
      excluded.insert(winner->candidate.name);
      report.iterations.push_back(std::move(step));
      continue;
    }
    StatusOr<Eigen::VectorXd> residuals_after = PredictionResiduals(extended, holdout, refit->state);
    if (!residuals_after.ok()) return residuals_after.status();
    const HoldoutComparison holdout_test = CompareHoldout(*holdout_residuals, *residuals_after, refit->sigma0);
    const StatusOr<double> after = holdout_test.rms_after_px;
    for (const std::string& name : winner->candidate.parameters) {
      const ParameterEstimate* estimate = FindEstimate(*refit, name);
      if (estimate == nullptr) continue;
      step.added.push_back({name, estimate->value, estimate->std, estimate->T, estimate->significant});
    }
    const double omega_before = current->sigma0 * current->sigma0 * current->redundancy;
    step.refit_drop = omega_before - refit->sigma0 * refit->sigma0 * refit->redundancy;
    step.rms_fit_after_px = refit->rms_px;
    step.rms_holdout_after_px = *after;
    step.sigma0_after = refit->sigma0;
    say(Format("iteration %.0f: ", iteration + 1) + winner->candidate.name +
        Format(" T = %.1f, p_holm = %.2g, separability %.2f", winner->test.T, winner->p_holm,
               winner->test.separability) +
        Format("; held-out RMS %.4f -> %.4f px", *holdout_rms, *after));
    step.holdout_z = holdout_test.z;
    step.holdout_p = holdout_test.p;
    // Refused only when the held-out residuals say the extended model predicts
    // worse beyond their own noise (one-sided test at alpha, docs "The loop").
    if (!holdout.empty() && (holdout_test.worse || holdout_test.p < options.alpha)) {
      step.decision = "not added: held-out RMS rose significantly" +
                      Format(" (z = %.2f, p = %.2g)", holdout_test.z, holdout_test.p);
      report.stop_reason = "held-out RMS stopped improving";
      report.iterations.push_back(std::move(step));
      break;
    }
    // Honest names: a winner whose class holds other members is reported as
    // the class; the model carries the winner's parameters, which fit the
    // data as well as any other member's (correlation above the threshold).
    std::string answer = winner->candidate.name;
    double closest = 0.0;
    if (winner->equivalence_class >= 0) {
      const EquivalenceClass& cls = step.classes[static_cast<size_t>(winner->equivalence_class)];
      for (const CandidateResult& mate : step.candidates) {
        if (&mate == winner || mate.equivalence_class != winner->equivalence_class) continue;
        const double rho = scored->tester->SignatureCorrelation(winner->candidate.parameters,
                                                                mate.candidate.parameters);
        if (rho <= kClassCorrelation) continue;  // in the class only through a third member
        answer += kClassMemberSeparator + mate.candidate.name;
        closest = std::max(closest, rho);
      }
      if (answer != winner->candidate.name) {
        say("  " + answer + ": not separable with these data" +
            Format(" (signature correlation up to %.4f); fitted as ", closest) +
            winner->candidate.name + "; would be separated by " + cls.separated_by);
      }
    }
    step.decision = "added " + answer;
    report.named.push_back(answer);
    model = extended;
    model.start = refit->state;
    current = std::move(refit);
    holdout_rms = after;
    holdout_residuals = std::move(residuals_after);
    report.iterations.push_back(std::move(step));
  }
  // The other way: insignificant parameters proposed for fixing.
  if (options.propose_fixing) {
    std::vector<const ParameterEstimate*> weak;
    for (const ParameterEstimate& p : current->parameters) {
      if (p.estimated && !p.significant && FixableAtZero(p.name)) weak.push_back(&p);
    }
    std::sort(weak.begin(), weak.end(),
              [](const ParameterEstimate* a, const ParameterEstimate* b) { return a->T < b->T; });
    if (weak.size() > static_cast<size_t>(options.max_fix_trials)) weak.resize(options.max_fix_trials);
    for (const ParameterEstimate* p : weak) {
      CalibrationProblemInput fixed = model;
      fixed.estimated.erase(std::find(fixed.estimated.begin(), fixed.estimated.end(), p->name));
      Status set = SetNamedValue(p->name, 0.0, &fixed.start);
      if (!set.ok()) continue;
      StatusOr<CalibrationResult> refit = Calibrate(fixed, options.calibration);
      if (!refit.ok()) continue;
      StatusOr<double> rms = PredictionRms(fixed, holdout, refit->state);
      if (!rms.ok()) continue;
      FixProposal proposal{p->name, p->T, *rms,
                           *rms <= *holdout_rms * (1.0 + options.fix_tolerance)};
      say("  fix " + p->name + Format(" (Gruen T = %.2f): held-out RMS %.4f px, ", p->T, *rms) +
          (proposal.proposed ? "proposed" : "kept"));
      report.fix_proposals.push_back(proposal);
    }
  }
  report.rms_fit_final_px = current->rms_px;
  report.diagnostics_final = ResidualDiagnostics(model, *current, image_centre_px);
  report.rms_holdout_final_px = *holdout_rms;
  report.final_result = std::move(current).value();
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  say(Format("stop: held-out RMS %.4f -> %.4f px in %.2f s; ", report.rms_holdout_baseline_px,
             report.rms_holdout_final_px, report.seconds) +
      report.stop_reason);
  return report;
}

}  // namespace robocal
