#pragma once
// Making a signed routine bundle on a technician's laptop (`tandem sign`): each routine file is
// validated, copied into the output folder under its own name, listed in the manifest with its
// version, size and SHA-256, and the manifest signed (Ed25519, detached, manifest.sig). Every file
// is written atomically, the signature last, so a half-written bundle never verifies.

#include <string>
#include <vector>

#include "bundle/bundle_import.hpp"
#include "bundle/keys.hpp"

namespace tandem::bundle {

struct SignedBundle {
  std::vector<std::string> files;  // routine files written
  Manifest manifest;
};

Result<SignedBundle> signBundle(const SecretKeyBytes& secret,
                                const std::vector<std::string>& routinePaths,
                                const std::string& outDir, const RoutineCheck& check,
                                std::uint64_t maxRoutineBytes);

}  // namespace tandem::bundle
