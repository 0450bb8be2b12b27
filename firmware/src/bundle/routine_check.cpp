#include "bundle/routine_check.hpp"

#include "core/routine_file.hpp"
#include "io/sha256.hpp"

namespace tandem::bundle {

RoutineCheck routineFileCheck() {
  return [](std::span<const std::byte> bytes) -> Result<RoutineFacts> {
    auto r = decodeRoutine(bytes, io::sha256Hex);
    if (!r) return std::unexpected(r.error());
    return RoutineFacts{r->id, r->version};
  };
}

ImportOptions boxImportOptions(const std::string& stateDir, const std::string& shippedDir,
                               std::vector<PublicKeyBytes> trustedKeys) {
  ImportOptions o;
  o.trustedKeys = std::move(trustedKeys);
  o.check = routineFileCheck();
  o.routinesDir = stateDir + "/routines";
  if (!shippedDir.empty()) o.otherRoutineDirs.push_back(shippedDir);
  o.maxRoutineBytes = kMaxRoutineFileBytes;
  return o;
}

}  // namespace tandem::bundle
