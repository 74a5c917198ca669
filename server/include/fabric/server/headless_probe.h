// Scripted probes of a fabric with the solver, for customers without a haptic device: a
// fingertip presses the middle of a 10 x 10 cm swatch pinned on its four edges ("press"),
// presses and strokes along the warp ("stroke"), or index and thumb pinch near the free edge
// of a swatch pinned along one edge ("pinch"). The result has the session-result form
// (schemas/session-result.schema.json) a haptic client uploads.
//
// Finger forces are the solver's fingertip contact reactions (State.fingers[k].force, the force
// the cloth exerts on the finger); the pinch squeeze is a stated script parameter (kPinchGrip),
// as the solver's contact model asks of its caller. A solver build without fingertip contact
// (no FingerState per scene finger) is refused with an error rather than given made-up forces.
#pragma once

#include <atomic>
#include <string>

#include <nlohmann/json.hpp>

#include "fabric/common/result.h"
#include "fabric/server/job_pool.h"
#include "fabric/sim/material.h"

namespace fabric::server {

enum class Probe { kPress, kStroke, kPinch };
const char* ToString(Probe probe);
Result<Probe> ProbeFromString(const std::string& name);

struct ProbeFabric {
  std::string id;
  int version = 0;
};

// Runs the probe to its end, or stops early (an error) when `control` asks it to.
Result<nlohmann::json> RunProbe(const sim::Material& material, Probe probe, const ProbeFabric& fabric,
                                const JobControl& control);

}  // namespace fabric::server
