// Fingertip contact inside the step (private to sim): detection and projection before the
// forces, the constraint filter before the solve, reactions and friction state after it.
#pragma once

#include "fabric/sim/model.h"
#include "fabric/sim/state.h"

namespace fabric::sim::internal {

// Finds the vertices inside each sphere (or still pressed onto it) and moves them onto the
// surface.
void DetectContacts(const Model& model, State& state) noexcept;

// Fills state.friction with this step's kinetic friction (after the forces are known).
void ApplyFriction(const Model& model, State& state) noexcept;

// Adds the contact constraints to the filter (after the pins, which win).
void ApplyContactFilter(const Model& model, State& state) noexcept;

// From state.reaction: each finger's force, its contact lists, and each contact's mode for
// the next step (stick, slide or release).
void FinishContacts(const Model& model, State& state) noexcept;

}  // namespace fabric::sim::internal
