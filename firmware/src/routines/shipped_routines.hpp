#pragma once
// The six exercises of the paper as shipped routines, recorded from the virtual Kinect (SPEC
// §3.2, §9): the canonical 1.75 m person (seed 0) performing each exercise twice, its true
// joints as a sensor in front that sees every one of them reports them (the skeleton model's
// jitter, none of its occlusion faults), turned into the expert's body frame by core's body-frame
// code. `tandem routines make --out DIR`
// writes them; firmware/routines/ holds the result.

#include "core/result.hpp"
#include "core/routine.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::routines {

// Deterministic: the same firmware makes the same bytes.
Result<Routine> makeShippedRoutine(virt::Exercise exercise);

}  // namespace tandem::routines
