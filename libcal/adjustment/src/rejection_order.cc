// RejectionOrder (rejection_order.h).
#include "robocal/rejection_order.h"

#include <algorithm>
#include <map>
#include <numeric>

namespace robocal {

std::vector<size_t> RejectionOrder(const std::vector<SnoopedObservation>& tests, double critical,
                                   double far_above_factor, bool all_at_once,
                                   const std::vector<bool>& skip_capture) {
  const auto skipped = [&skip_capture](int capture) {
    return capture >= 0 && static_cast<size_t>(capture) < skip_capture.size() &&
           skip_capture[static_cast<size_t>(capture)];
  };
  std::vector<size_t> failing;
  for (size_t i = 0; i < tests.size(); ++i) {
    if (tests[i].T > critical && !skipped(tests[i].capture)) failing.push_back(i);
  }
  // Largest T first; ties keep the input order.
  std::stable_sort(failing.begin(), failing.end(),
                   [&tests](size_t a, size_t b) { return tests[a].T > tests[b].T; });
  if (all_at_once) return failing;
  std::vector<size_t> order;
  std::map<int, int> taken;  // per capture
  for (const size_t i : failing) {
    const SnoopedObservation& test = tests[i];
    if (taken[test.capture] > 0 && test.T <= far_above_factor * critical) continue;
    ++taken[test.capture];
    order.push_back(i);
  }
  return order;
}

}  // namespace robocal
