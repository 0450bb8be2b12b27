#pragma once
// The import's and the signer's routine check: the routine file codec (core/routine_file.hpp)
// decodes and validates every byte; the import needs the id and version of what it decoded.

#include "bundle/bundle_import.hpp"

namespace tandem::bundle {

RoutineCheck routineFileCheck();
// ImportOptions with the routine codec, its size limit and the box's folders.
ImportOptions boxImportOptions(const std::string& stateDir, const std::string& shippedDir,
                               std::vector<PublicKeyBytes> trustedKeys);

}  // namespace tandem::bundle
