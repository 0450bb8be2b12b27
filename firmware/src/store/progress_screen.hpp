#pragma once
// The stored progress on the result screen (SPEC §8): the one place where the store's data
// meets the screen's fields.

#include "display/screens.hpp"
#include "store/session_writer.hpp"

namespace tandem::store {

// Into the result screen: the history, the trend line and the verdict. No allocation when the
// screen's costHistory has kTrendHistoryMax reserved (the loop reserves it at start).
void showProgress(const ProgressSnapshot& p, display::ResultScreen& screen);

}  // namespace tandem::store
