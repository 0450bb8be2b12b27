#pragma once
// The figures of `tandem eval tracking` as a table or JSON on standard output: the virtual
// people's (eval/virtual_tracking.hpp) and the real depth's (eval/tracking_real.hpp).

#include "eval/tracking_real.hpp"
#include "eval/virtual_tracking.hpp"

namespace tandem::cli {

void printVirtualTracking(const eval::VirtualTrackingReport& report,
                          const eval::VirtualTrackingOptions& options, bool json);
void printRealTracking(const eval::RealTrackingReport& report, bool json);

}  // namespace tandem::cli
