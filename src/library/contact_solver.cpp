// The contact solver (contact_solver.h): bounded least squares with Ceres.

#include "handshape/library/contact_solver.h"

#include "handshape/core/assert.h"
#include "handshape/kinematics/forward_kinematics.h"

#include <algorithm>
#include <ceres/ceres.h>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>

namespace handshape {
namespace {

// Residual per degree a named surface's contact line lies outside its cone:
// 10 degrees outside weigh like a 1 mm gap.
constexpr double kAnglePerDegree = 0.1;

// Which digit a part moves with: 0 thumb, 1..4 index..pinky, -1 palm.
int digitOf(Part p) {
  const int i = static_cast<int>(p);
  if (i < 3) return 0;
  if (i < 15) return 1 + (i - 3) / 3;
  return -1;
}

int digitOf(Control c) {
  const int i = static_cast<int>(c);
  return i < 4 ? 0 : 1 + (i - 4) / 3;
}

double hinge(double v) { return v > 0 ? v : 0; }

// Everything one evaluation needs; shared by the Ceres functor and the
// final checks.
struct Problem {
  const HandModel* model = nullptr;
  const LibraryEntry* entry = nullptr;
  const ContactSolverSettings* settings = nullptr;
  std::vector<Control> free;
  HandshapeControls start;
  std::vector<PartPair> pairs;  // pairs that a free control can move

  HandshapeControls controlsAt(const double* x) const {
    HandshapeControls c = start;
    for (std::size_t i = 0; i < free.size(); ++i) set(c, free[i], x[i]);
    return c;
  }

  double allowedDepth(Part a, Part b) const {
    double allowed = settings->check.contacts.touch_tolerance_mm;
    for (const AllowedOverlap& o : entry->allowed_overlaps)
      if ((o.a == a && o.b == b) || (o.a == b && o.b == a))
        allowed = std::max(allowed, o.max_depth_mm);
    return allowed;
  }

  int residualCount() const {
    return static_cast<int>(3 * entry->contacts.size() + pairs.size() + free.size());
  }

  // Writes the residuals; `with_start` adds the pull back to the start.
  void evaluate(const double* x, double* r, bool with_start) const {
    const HandshapeControls c = controlsAt(x);
    HandPose pose;
    poseFromControls(*model, c, pose);
    const HandCapsules capsules = handCapsules(*model, pose, settings->check.capsules);
    const ContactSettings& cs = settings->check.contacts;
    std::size_t k = 0;
    const double cone = cs.surface_cone_deg - settings->cone_margin_deg;
    for (const Contact& contact : entry->contacts) {
      const ContactMeasure m = measureContact(pose, capsules, contact, cs);
      // Aim a margin inside the range, but never past its middle.
      const double lo = contact.minGap(cs), hi = contact.maxGap(cs);
      const double margin = std::min(settings->gap_margin_mm, (hi - lo) / 2);
      r[k++] = hinge(m.gap_mm - (hi - margin)) + hinge((lo + margin) - m.gap_mm);
      r[k++] = kAnglePerDegree * hinge(m.angle_a_deg - cone);
      r[k++] = kAnglePerDegree * hinge(m.angle_b_deg - cone);
    }
    for (const PartPair& p : pairs) {
      const double depth = -surfaceGap(capsules, p.a, p.b);
      r[k++] = hinge(depth - (allowedDepth(p.a, p.b) - settings->overlap_margin_mm));
    }
    for (std::size_t i = 0; i < free.size(); ++i)
      r[k++] = with_start ? settings->start_weight_per_deg * (x[i] - get(start, free[i])) : 0.0;
  }

  double violation(const double* x) const {
    std::vector<double> r(static_cast<std::size_t>(residualCount()));
    evaluate(x, r.data(), false);
    double sum = 0;
    for (double v : r) sum += v * v;
    return 0.5 * sum;
  }
};

struct Functor {
  const Problem* problem;
  bool operator()(double const* const* parameters, double* residuals) const {
    problem->evaluate(parameters[0], residuals, true);
    return true;
  }
};

struct RunResult {
  std::vector<double> x;
  double initial_cost = 0;
  double final_cost = 0;
  std::string message;
};

RunResult runCeres(const Problem& problem, std::vector<double> x) {
  const int n = static_cast<int>(x.size());
  auto* cost =
      new ceres::DynamicNumericDiffCostFunction<Functor, ceres::CENTRAL>(new Functor{&problem});
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(problem.residualCount());
  ceres::Problem ceres_problem;  // takes ownership of `cost`
  ceres_problem.AddResidualBlock(cost, nullptr, x.data());
  const JointLimits& limits = problem.model->limits();
  for (int i = 0; i < n; ++i) {
    const RangeDeg range = controlRange(limits, problem.free[static_cast<std::size_t>(i)]);
    ceres_problem.SetParameterLowerBound(x.data(), i, range.min);
    ceres_problem.SetParameterUpperBound(x.data(), i, range.max);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = problem.settings->max_iterations;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &ceres_problem, &summary);
  RunResult out;
  out.x = std::move(x);
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.message = summary.message;
  return out;
}

// Every contact holds and every overlap is allowed, at controls c.
bool meets(const HandModel& model, const LibraryEntry& entry, const ContactSolverSettings& s,
           const HandshapeControls& c, std::vector<CheckedContact>* contacts,
           std::vector<CheckedCollision>* collisions) {
  HandPose pose;
  ClampReport clamps;
  poseFromControls(model, c, pose, &clamps);
  const HandCapsules capsules = handCapsules(model, pose, s.check.capsules);
  std::vector<CheckedContact> measured;
  bool ok = clamps.empty();
  for (const Contact& contact : entry.contacts) {
    measured.push_back({contact, measureContact(pose, capsules, contact, s.check.contacts)});
    ok = ok && measured.back().measure.holds();
  }
  std::vector<CheckedCollision> overlapping =
      checkCollisions(capsules, entry.allowed_overlaps, s.check.contacts);
  for (const CheckedCollision& cc : overlapping) ok = ok && cc.ok();
  if (contacts) *contacts = std::move(measured);
  if (collisions) *collisions = std::move(overlapping);
  return ok;
}

}  // namespace

bool ContactSolverSettings::isValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(gap_margin_mm >= 0 && overlap_margin_mm >= 0 && cone_margin_deg >= 0))
    return fail("margins must be >= 0");
  if (!(start_weight_per_deg >= 0)) return fail("start_weight_per_deg must be >= 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (restarts < 0) return fail("restarts must be >= 0");
  if (!(round_to_deg >= 0)) return fail("round_to_deg must be >= 0");
  return true;
}

std::vector<Control> controlsOfContactDigits(const std::vector<Contact>& contacts) {
  std::set<int> digits;
  for (const Contact& c : contacts)
    for (Part p : {c.a.part, c.b.part})
      if (digitOf(p) >= 0) digits.insert(digitOf(p));
  std::vector<Control> out;
  for (int i = 0; i < kControlCount; ++i)
    if (digits.count(digitOf(static_cast<Control>(i)))) out.push_back(static_cast<Control>(i));
  return out;
}

ContactSolveReport solveContacts(const HandModel& model, const LibraryEntry& entry,
                                 const ContactSolverSettings& settings) {
  std::string why;
  HANDSHAPE_ASSERT(settings.isValid(&why), "invalid ContactSolverSettings");
  Problem problem;
  problem.model = &model;
  problem.entry = &entry;
  problem.settings = &settings;
  problem.free = !settings.free_controls.empty()  ? settings.free_controls
                 : !entry.solver_controls.empty() ? entry.solver_controls
                                                  : controlsOfContactDigits(entry.contacts);
  // Start from the controls clamped into range: the solver's bounds.
  problem.start = entry.handshape.controls;
  for (int i = 0; i < kControlCount; ++i) {
    const auto c = static_cast<Control>(i);
    set(problem.start, c, controlRange(model.limits(), c).clamp(get(problem.start, c)));
  }
  std::set<int> moving;
  for (Control c : problem.free) moving.insert(digitOf(c));
  for (const PartPair& p : collisionPairs())
    if (moving.count(digitOf(p.a)) || moving.count(digitOf(p.b))) problem.pairs.push_back(p);

  ContactSolveReport report;
  report.free_controls = problem.free;
  report.controls = problem.start;
  std::vector<double> x0;
  for (Control c : problem.free) x0.push_back(get(problem.start, c));

  // An entry that already meets its contacts is left alone: the solver only
  // changes what needs changing, and solving a solved file changes nothing.
  const bool already = meets(model, entry, settings, problem.start, nullptr, nullptr);
  if (!problem.free.empty() && !already) {
    std::mt19937 rng(20240611u);  // fixed: the same input always gives the same result
    auto unit = [&] { return static_cast<double>(rng() >> 5) / static_cast<double>(1u << 27); };
    // A run that meets every contact beats one that does not; among those,
    // one that also keeps the margins (violation ~0) beats one at the edge of
    // a tolerance; then the smaller total change wins.
    constexpr double kKeepsMargins = 1e-4;
    struct Best {
      bool solved = false;
      double violation = 0;  // residual cost with the margins, without the pull to the start
      double change = 0;     // total |change|, degrees
      RunResult run;
      bool keepsMargins() const { return violation <= kKeepsMargins; }
      bool betterThan(const Best& o) const {
        if (solved != o.solved) return solved;
        if (!solved) return violation < o.violation;
        if (keepsMargins() != o.keepsMargins()) return keepsMargins();
        return keepsMargins() ? change < o.change : violation < o.violation;
      }
    };
    std::optional<Best> best;
    for (int start = 0; start <= settings.restarts; ++start) {
      std::vector<double> x = x0;
      if (start > 0)
        for (std::size_t i = 0; i < x.size(); ++i) {
          const RangeDeg range = controlRange(model.limits(), problem.free[i]);
          x[i] = range.clamp(x[i] + (unit() - 0.5) * 0.6 * range.span());
        }
      Best candidate;
      candidate.run = runCeres(problem, std::move(x));
      ++report.starts;
      const std::vector<double>& rx = candidate.run.x;
      candidate.solved =
          meets(model, entry, settings, problem.controlsAt(rx.data()), nullptr, nullptr);
      candidate.violation = problem.violation(rx.data());
      for (std::size_t i = 0; i < x0.size(); ++i) candidate.change += std::abs(rx[i] - x0[i]);
      if (!best || candidate.betterThan(*best)) best = std::move(candidate);
      // The nearest solution with room to spare: no need to search further.
      if (start == 0 && best->solved && best->keepsMargins()) break;
    }
    std::vector<double> x = best->run.x;
    report.initial_cost = best->run.initial_cost;
    report.final_cost = best->run.final_cost;
    report.message = best->run.message;
    if (settings.round_to_deg > 0) {
      std::vector<double> rounded = x;
      // Divide by the integer 1/step when there is one, so 0.1 steps print
      // as 3.8 rather than 3.8000000000000003.
      const double inverse = std::round(1.0 / settings.round_to_deg);
      const bool integral = std::abs(inverse * settings.round_to_deg - 1.0) < 1e-12;
      for (double& v : rounded)
        v = integral ? std::round(v * inverse) / inverse
                     : std::round(v / settings.round_to_deg) * settings.round_to_deg;
      for (std::size_t i = 0; i < rounded.size(); ++i)
        rounded[i] = controlRange(model.limits(), problem.free[i]).clamp(rounded[i]);
      const bool rounded_ok =
          meets(model, entry, settings, problem.controlsAt(rounded.data()), nullptr, nullptr);
      if (rounded_ok || !best->solved) x = rounded;
    }
    report.controls = problem.controlsAt(x.data());
  }
  report.solved =
      meets(model, entry, settings, report.controls, &report.contacts, &report.collisions);
  const HandshapeControls& original = entry.handshape.controls;
  for (int i = 0; i < kControlCount; ++i) {
    const auto c = static_cast<Control>(i);
    if (std::abs(get(report.controls, c) - get(original, c)) >= 0.05)
      report.changes.push_back({c, get(original, c), get(report.controls, c)});
  }
  return report;
}

}  // namespace handshape
