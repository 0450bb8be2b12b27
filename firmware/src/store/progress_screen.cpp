#include "store/progress_screen.hpp"

namespace tandem::store {

void showProgress(const ProgressSnapshot& p, display::ResultScreen& screen) {
  screen.costHistory.assign(p.history.begin(),
                            p.history.begin() + static_cast<std::ptrdiff_t>(p.count));
  screen.trendSlope = p.slope;
  screen.trendIntercept = p.intercept;
  screen.verdict = p.verdict;
}

}  // namespace tandem::store
