#pragma once
// What `tandem routines` prints: the library the box offers, one line or JSON object per
// routine, and one routine file's header with its steps and content hash.

#include "core/routine.hpp"
#include "routines/library.hpp"

namespace tandem::cli {

void printLibrary(const routines::Library& lib, bool json);
void printRoutine(const Routine& routine, bool json);

}  // namespace tandem::cli
