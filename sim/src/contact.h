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

// After a solve, from its state.reaction (before FinishContacts): a contact can only push, and
// the one whose normal reaction pulls the cloth towards the finger more than twice as hard as it
// pressed on it the step before, or as it takes to stop the vertex against the finger
// (m |v - v_f| / h), or a contact caught ahead of a fast finger that pulls at all, drags the
// cloth with the finger instead of letting go (a stuck vertex behind a finger that
// starts to sweep, a finger lifting faster than a stiff cloth can follow). The one that pulls
// the most beyond its bound is let go for this step: its filter is made free, its prescribed
// velocity change and friction are removed (from state.rhs too), and it leaves the contact
// lists. Pinches are left alone: their squeeze is given. Returns the number let go (0 or 1);
// the caller solves again and asks again.
int ReleasePullingContacts(const Model& model, State& state) noexcept;

// From state.reaction: each finger's force, its contact lists, and each contact's mode for
// the next step (stick, slide or release).
void FinishContacts(const Model& model, State& state) noexcept;

}  // namespace fabric::sim::internal
