#include "contact.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fabric/sim/contact.h"
#include "system.h"

namespace fabric::sim {

bool FingerSpec::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error) *error = "finger '" + name + "': " + msg;
    return false;
  };
  if (name != "index" && name != "thumb") return fail("the name must be index or thumb");
  if (!(std::isfinite(radius) && radius > 0.0 && radius <= 0.1)) return fail("radius must lie in (0, 0.1] m");
  for (size_t k = 0; k < path.size(); ++k) {
    if (!std::isfinite(path[k].t) || !path[k].center.allFinite()) return fail("path has a non-finite keyframe");
    if (k > 0 && !(path[k].t > path[k - 1].t)) return fail("path times must increase");
  }
  for (double mu : {friction_static, friction_kinetic}) {
    if (!(std::isfinite(mu) && mu >= 0.0 && mu <= 10.0)) return fail("friction coefficients must lie in [0, 10]");
  }
  if (friction_kinetic > friction_static) return fail("kinetic friction must not exceed static friction");
  if (!(restitution >= 0.0 && restitution <= 1.0)) return fail("restitution must lie in [0, 1]");
  if (!(std::isfinite(grip) && grip >= 0.0 && grip <= 100.0)) return fail("grip must lie in [0, 100] N");
  return true;
}

Eigen::Vector3d PathPosition(const FingerSpec& finger, double t) {
  const auto& p = finger.path;
  if (p.empty()) return Eigen::Vector3d::Zero();
  if (t <= p.front().t) return p.front().center;
  if (t >= p.back().t) return p.back().center;
  const auto it = std::upper_bound(p.begin(), p.end(), t, [](double v, const Keyframe& k) { return v < k.t; });
  const Keyframe& b = *it;
  const Keyframe& a = *(it - 1);
  const double s = (t - a.t) / (b.t - a.t);
  return (1.0 - s) * a.center + s * b.center;
}

Eigen::Vector3d PathVelocity(const FingerSpec& finger, double t) {
  const auto& p = finger.path;
  if (p.size() < 2 || t < p.front().t || t >= p.back().t) return Eigen::Vector3d::Zero();
  const auto it = std::upper_bound(p.begin(), p.end(), t, [](double v, const Keyframe& k) { return v < k.t; });
  return (it->center - (it - 1)->center) / (it->t - (it - 1)->t);
}

void SetFingersFromPaths(const Model& model, State& state) noexcept {
  for (size_t k = 0; k < model.fingers.size(); ++k) {
    const FingerSpec& f = model.fingers[k];
    if (f.path.empty()) continue;
    state.fingers[k].center = PathPosition(f, state.time);
    // the mean velocity over the step, so the sphere lands where the path says at t + h
    state.fingers[k].velocity = (PathPosition(f, state.time + model.dt) - state.fingers[k].center) / model.dt;
  }
}

namespace internal {
namespace {

constexpr double kKeepSlack = 1e-2;   // a pressed vertex stays in contact within 1 % of the radius
constexpr double kPinchCosine = 0.94;  // normals within about 20° of opposite make a pinch
constexpr double kStickSpeed = 1e-4;   // m/s: a slide slower than this after the step sticks
constexpr double kDragFactor = 2.0;    // a contact pulling more than twice its bound drags (below)
constexpr double kAheadSpacing = 0.5;  // a finger's reach within a step caught ahead, of the mesh spacing

// The coefficients (α0, α1) of f's part in the plane of two unit normals, α0 n0 + α1 n1 (half
// of each projection when the normals are nearly parallel)
Eigen::Vector2d WedgeSplit(const Eigen::Vector3d& n0, const Eigen::Vector3d& n1, const Eigen::Vector3d& f) {
  const double c = n0.dot(n1), f0 = n0.dot(f), f1 = n1.dot(f);
  const double det = 1.0 - c * c;
  if (!(det > 1e-12)) return Eigen::Vector2d(0.5 * f0, 0.5 * f1);
  return Eigen::Vector2d((f0 - c * f1) / det, (f1 - c * f0) / det);
}

Eigen::Vector3d OutwardNormal(const Eigen::Vector3d& d) {
  const double len = d.norm();
  return len > 1e-300 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
}

// finger velocity, friction coefficients and restitution seen by a contact
struct ContactMaterial {
  Eigen::Vector3d velocity;
  double mu_s, mu_k, restitution;
};

ContactMaterial MaterialOf(const Model& model, const State& state, const VertexContact& c) {
  if (c.mask != 3) {
    const int k = c.mask == 1 ? 0 : 1;
    const FingerSpec& f = model.fingers[k];
    return {state.fingers[k].velocity, f.friction_static, f.friction_kinetic, f.restitution};
  }
  const FingerSpec& a = model.fingers[0];
  const FingerSpec& b = model.fingers[1];
  return {0.5 * (state.fingers[0].velocity + state.fingers[1].velocity), 0.5 * (a.friction_static + b.friction_static),
          0.5 * (a.friction_kinetic + b.friction_kinetic), 0.5 * (a.restitution + b.restitution)};
}

// the free part of a vector at a sliding contact: the tangent plane, the pinch plane, or the
// line of a wedge
Eigen::Vector3d TangentPart(const VertexContact& c, const Eigen::Vector3d& w) {
  switch (c.kind) {
    case ContactKind::kSingle: {
      const Eigen::Vector3d& n = c.normal[c.mask == 1 ? 0 : 1];
      return w - n.dot(w) * n;
    }
    case ContactKind::kPinch: {
      const Eigen::Vector3d a = (c.normal[0] - c.normal[1]).normalized();
      return w - a.dot(w) * a;
    }
    case ContactKind::kWedge: {
      const Eigen::Vector3d line = c.normal[0].cross(c.normal[1]).normalized();
      return line.dot(w) * line;
    }
  }
  return w;
}

}  // namespace

void DetectContacts(const Model& model, State& state) noexcept {
  const int nf = static_cast<int>(model.fingers.size());
  state.friction.setZero();
  state.contact_vertices.clear();
  for (auto& f : state.fingers) {
    f.contacts.clear();
    f.num_sticking = 0;
    f.num_pinched = 0;
  }
  // cheap rejection: a finger farther from the cloth's bounding box than its radius touches nothing
  Eigen::Vector3d lo = state.x.segment<3>(0), hi = lo;
  for (int i = 1; i < model.num_vertices; ++i) {
    lo = lo.cwiseMin(state.x.segment<3>(3 * i));
    hi = hi.cwiseMax(state.x.segment<3>(3 * i));
  }
  bool near[2] = {false, false};
  bool any = false;
  for (int k = 0; k < nf; ++k) {
    const Eigen::Vector3d& c = state.fingers[k].center;
    const Eigen::Vector3d gap = (lo - c).cwiseMax(c - hi).cwiseMax(0.0);
    // within reach this step: touching, or reached while the finger moves over the step
    const double reach = model.fingers[k].radius * (1.0 + kKeepSlack) + model.dt * state.fingers[k].velocity.norm();
    near[k] = gap.norm() <= reach;
    any = any || near[k];
  }

  for (int i = 0; i < model.num_vertices; ++i) {
    VertexContact& vc = state.contact[i];
    if (!any || model.is_pinned[i]) {
      vc = VertexContact{};
      continue;
    }
    auto xi = state.x.segment<3>(3 * i);
    std::uint8_t mask = 0, ahead = 0;
    double ahead_speed = 0.0;
    Eigen::Vector3d ahead_normal = Eigen::Vector3d::Zero();
    for (int k = 0; k < nf; ++k) {
      if (!near[k]) continue;
      const double r = model.fingers[k].radius;
      const Eigen::Vector3d d = xi - state.fingers[k].center;
      const double r2 = d.squaredNorm();
      // inside, or pressed onto the surface last step and not pulling away
      const bool kept = (vc.mask >> k & 1) && vc.mode != ContactMode::kNone && vc.normal_force > 0.0 &&
                        r2 < r * r * (1.0 + kKeepSlack) * (1.0 + kKeepSlack);
      if (r2 < r * r || kept) {
        mask |= static_cast<std::uint8_t>(1 << k);
        vc.normal[k] = OutwardNormal(d);
      } else if (const double reach = r + model.dt * state.fingers[k].velocity.norm(); r2 < reach * reach) {
        // outside now, but the finger's own motion would carry it more than the slack inside
        // within the step: projected onto the surface next step, it would gain the elastic
        // energy ½ d' K_ii d (d the move, K_ii its stiffness block of the last step) without
        // any force paying for it. Where that exceeds the energy guard's budget (a stiff cloth
        // and a fast finger pushing in its plane), it is caught at the surface as the finger
        // reaches it (below). Elsewhere (a soft cloth, a push out of its plane, a finger that
        // crosses most of a cell in a step, where the linearised solve could not move the
        // vertex that far faithfully either) it is left to come inside, as before.
        const Eigen::Vector3d end = xi - state.fingers[k].center - model.dt * state.fingers[k].velocity;
        const double depth = r - end.norm();
        if (depth > kKeepSlack * r && depth < kAheadSpacing * model.vertex_spacing[i]) {
          const Eigen::Vector3d move = depth * OutwardNormal(end);
          double stiffness = move.dot(MembraneDiagonal(model, state, i) * move);
          if (model.components.bending) stiffness += model.bending.diag[i] * move.squaredNorm();
          if (0.5 * stiffness > state.guard.budget) {
            ahead |= static_cast<std::uint8_t>(1 << k);
            ahead_speed = depth / model.dt;
            ahead_normal = OutwardNormal(end);
          }
        }
      }
    }
    vc.ahead_speed = 0.0;
    vc.ahead = false;
    if (mask == 0 && (ahead == 1 || ahead == 2)) {
      // A fast finger meets a vertex: rather than let it in and move it onto the surface
      // afterwards (a jump that no force pays for: the energy the stiff cloth gains from it is
      // not work the finger feels, and a haptic rendering of that is active), the contact starts
      // now, along the normal of the sphere where it will be at the end of the step and with
      // the velocity that puts the vertex on that sphere then, so the solve pushes it and the
      // reaction carries the work. It stays where it is.
      const int k = ahead == 1 ? 0 : 1;
      if (vc.mask != ahead || vc.mode == ContactMode::kNone) {
        vc.mode = ContactMode::kSlide;
        vc.normal_force = 0.0;
      }
      vc.mask = ahead;
      vc.kind = ContactKind::kSingle;
      vc.normal[k] = ahead_normal;
      vc.ahead = true;
      vc.ahead_speed = ahead_speed;
      state.contact_vertices.push_back(i);
      state.fingers[k].contacts.push_back(i);
      continue;
    }
    if (mask == 0) {
      vc = VertexContact{};
      continue;
    }
    if (mask != vc.mask || vc.mode == ContactMode::kNone) {  // a new contact starts sliding
      vc.mode = ContactMode::kSlide;
      vc.normal_force = 0.0;
    }
    vc.mask = mask;

    // move the vertex onto the surface(s)
    if (mask != 3) {
      const int k = mask == 1 ? 0 : 1;
      vc.kind = ContactKind::kSingle;
      xi = state.fingers[k].center + model.fingers[k].radius * vc.normal[k];
    } else if (vc.normal[0].dot(vc.normal[1]) < -kPinchCosine) {
      vc.kind = ContactKind::kPinch;
      xi = 0.5 * (state.fingers[0].center + model.fingers[0].radius * vc.normal[0] + state.fingers[1].center +
                  model.fingers[1].radius * vc.normal[1]);
    } else {
      vc.kind = ContactKind::kWedge;
      // alternate projections converge to the circle where the two spheres meet
      for (int pass = 0; pass < 8; ++pass) {
        for (int k = 0; k < 2; ++k) {
          vc.normal[k] = OutwardNormal(xi - state.fingers[k].center);
          xi = state.fingers[k].center + model.fingers[k].radius * vc.normal[k];
        }
      }
      vc.normal[0] = OutwardNormal(xi - state.fingers[0].center);
    }
    state.contact_vertices.push_back(i);
    for (int k = 0; k < nf; ++k) {
      if (mask >> k & 1) state.fingers[k].contacts.push_back(i);
    }
    if (vc.kind == ContactKind::kPinch) {
      for (int k = 0; k < 2; ++k) ++state.fingers[k].num_pinched;
    }
  }

  // a pinch squeezes with the stated grip from its first step on, and holds if it can
  const int pinched = nf == 2 ? state.fingers[0].num_pinched : 0;
  const double grip_per_vertex = pinched > 0 ? 0.5 * (state.fingers[0].grip + state.fingers[1].grip) / pinched : 0.0;
  for (int i : state.contact_vertices) {
    VertexContact& vc = state.contact[i];
    if (vc.kind != ContactKind::kPinch || grip_per_vertex <= 0.0) continue;
    if (vc.normal_force == 0.0 && MaterialOf(model, state, vc).mu_s > 0.0) vc.mode = ContactMode::kStick;
    vc.normal_force = std::max(vc.normal_force, 2.0 * grip_per_vertex);
  }
}

void ApplyFriction(const Model& model, State& state) noexcept {
  // kinetic friction on sliding vertices: mu_k times the last normal reaction against the
  // slip, never more than would stop the slip against the vertex's own inertia and load
  const double h = model.dt;
  for (int i : state.contact_vertices) {
    VertexContact& vc = state.contact[i];
    const ContactMaterial cm = MaterialOf(model, state, vc);
    vc.slip = TangentPart(vc, state.v.segment<3>(3 * i) - cm.velocity);
    if (vc.mode != ContactMode::kSlide || vc.normal_force <= 0.0 || cm.mu_k <= 0.0) continue;
    const double speed = vc.slip.norm();
    if (speed <= 0.0) continue;
    const double stopping = model.mass[i] * speed / h + TangentPart(vc, state.force.segment<3>(3 * i)).norm();
    const double magnitude = std::min(cm.mu_k * vc.normal_force, stopping);
    state.friction.segment<3>(3 * i) = -magnitude / speed * vc.slip;
  }
}

void ApplyContactFilter(const Model& model, State& state) noexcept {
  for (int i : state.contact_vertices) {
    const VertexContact& vc = state.contact[i];
    const ContactMaterial cm = MaterialOf(model, state, vc);
    const Eigen::Vector3d v = state.v.segment<3>(3 * i);
    auto z = state.z.segment<3>(3 * i);
    if (vc.mode == ContactMode::kStick) {  // moves with the finger
      state.filter[i] = FilterKind::kFixed;
      z = cm.velocity - v;
      continue;
    }
    // normal velocity after the step: the finger's, plus the rebound of an approach
    auto target = [&](const Eigen::Vector3d& n, const Eigen::Vector3d& finger_velocity) {
      const double approach = (v - finger_velocity).dot(n);
      return finger_velocity.dot(n) + cm.restitution * std::max(0.0, -approach);
    };
    switch (vc.kind) {
      case ContactKind::kSingle: {
        const int k = vc.mask == 1 ? 0 : 1;
        const Eigen::Vector3d& n = vc.normal[k];
        state.filter[i] = FilterKind::kOneAxis;
        state.filter_p[i] = n;
        // a contact caught ahead of the finger is pushed onto where the sphere will be
        const double normal_velocity = vc.ahead ? vc.ahead_speed : target(n, state.fingers[k].velocity);
        z = (normal_velocity - v.dot(n)) * n;
        break;
      }
      case ContactKind::kPinch: {
        const Eigen::Vector3d a = (vc.normal[0] - vc.normal[1]).normalized();
        state.filter[i] = FilterKind::kOneAxis;
        state.filter_p[i] = a;
        z = (cm.velocity.dot(a) - v.dot(a)) * a;
        break;
      }
      case ContactKind::kWedge: {
        const Eigen::Vector3d& n0 = vc.normal[0];
        const Eigen::Vector3d& n1 = vc.normal[1];
        const Eigen::Vector3d q = (n1 - n1.dot(n0) * n0).normalized();
        state.filter[i] = FilterKind::kTwoAxes;
        state.filter_p[i] = n0;
        state.filter_q[i] = q;
        // Δv = a n0 + b q meets both normal velocity targets
        const double a = target(n0, state.fingers[0].velocity) - v.dot(n0);
        const double b = (target(n1, state.fingers[1].velocity) - v.dot(n1) - a * n0.dot(n1)) / q.dot(n1);
        z = a * n0 + b * q;
        break;
      }
    }
  }
}

int ReleasePullingContacts(const Model& model, State& state) noexcept {
  const double h = model.dt;
  // the contact that pulls the most beyond its bound; only that one is let go per solve: the
  // others' reactions change once it is (a stuck vertex dragged behind a sweeping finger drags
  // the cloth in front of it against the finger too)
  int worst = -1;
  double worst_excess = 0.0;
  for (int i : state.contact_vertices) {
    const VertexContact& vc = state.contact[i];
    if (vc.kind == ContactKind::kPinch) continue;
    const Eigen::Vector3d f = state.reaction.segment<3>(3 * i);
    const ContactMaterial cm = MaterialOf(model, state, vc);
    // the pull a contact may exert for one step: what it pressed with, or what stops the
    // vertex's own motion relative to the finger; up to twice that it is the one-step lag of
    // the release at the end of the step (ordinary lift-offs pull up to about 1.2 times it),
    // beyond it the cloth is being dragged. A contact caught ahead has not touched yet: if it
    // pulls at all, the vertex would not have met the finger
    const double bound =
        vc.ahead ? 0.0
                 : kDragFactor * std::max(vc.normal_force, model.mass[i] * (state.v.segment<3>(3 * i) - cm.velocity).norm() / h);
    double pull = 0.0;
    if (vc.kind == ContactKind::kSingle) {
      pull = -vc.normal[vc.mask == 1 ? 0 : 1].dot(f);
    } else {  // wedge: the normal reaction split onto the two normals, as FinishContacts does
      const Eigen::Vector2d a = WedgeSplit(vc.normal[0], vc.normal[1], f);
      pull = -a.minCoeff();
    }
    if (pull - bound > worst_excess) {
      worst = i;
      worst_excess = pull - bound;
    }
  }
  if (worst < 0) return 0;
  const int i = worst;
  state.filter[i] = FilterKind::kFree;
  state.z.segment<3>(3 * i).setZero();
  state.impulse.segment<3>(3 * i) -= h * state.friction.segment<3>(3 * i);
  state.friction.segment<3>(3 * i).setZero();
  state.reaction.segment<3>(3 * i).setZero();
  state.contact[i] = VertexContact{};
  // drop it from the contact lists (in place: no allocation)
  auto& cv = state.contact_vertices;
  cv.erase(std::remove(cv.begin(), cv.end(), i), cv.end());
  for (FingerState& fs : state.fingers) fs.contacts.erase(std::remove(fs.contacts.begin(), fs.contacts.end(), i), fs.contacts.end());
  ++state.guard.released_contacts;
  return 1;
}

void FinishContacts(const Model& model, State& state) noexcept {
  for (auto& f : state.fingers) f.force.setZero();
  const int pinched = model.fingers.size() == 2 ? state.fingers[0].num_pinched : 0;
  const double grip_per_vertex = pinched > 0 ? 0.5 * (state.fingers[0].grip + state.fingers[1].grip) / pinched : 0.0;
  for (int i : state.contact_vertices) {
    VertexContact& vc = state.contact[i];
    const ContactMaterial cm = MaterialOf(model, state, vc);
    // what the fingers did to the cloth: the constraint reaction plus kinetic friction
    const Eigen::Vector3d f = state.reaction.segment<3>(3 * i);
    const Eigen::Vector3d total = f + state.friction.segment<3>(3 * i);
    double normal = 0.0;
    Eigen::Vector3d tangential = Eigen::Vector3d::Zero();
    switch (vc.kind) {
      case ContactKind::kSingle: {
        const int k = vc.mask == 1 ? 0 : 1;
        normal = vc.normal[k].dot(f);
        tangential = f - normal * vc.normal[k];
        state.fingers[k].force -= total;
        break;
      }
      case ContactKind::kPinch: {
        // the net push along the axis comes from the finger on that side; the squeeze
        // presses back on both; the rest is shared
        const Eigen::Vector3d a = (vc.normal[0] - vc.normal[1]).normalized();
        const double along = a.dot(f);
        const int pusher = along >= 0.0 ? 0 : 1;
        state.fingers[pusher].force -= along * a;
        const Eigen::Vector3d rest = total - along * a;
        // the squeezed cloth pushes each finger back towards its own centre (-n_k)
        for (int k = 0; k < 2; ++k) state.fingers[k].force -= 0.5 * rest + grip_per_vertex * vc.normal[k];
        normal = std::abs(along) + 2.0 * grip_per_vertex;
        tangential = f - along * a;
        break;
      }
      case ContactKind::kWedge: {
        // split the normal reaction onto the two normals: f_n = α0 n0 + α1 n1
        const Eigen::Vector3d& n0 = vc.normal[0];
        const Eigen::Vector3d& n1 = vc.normal[1];
        const Eigen::Vector2d a = WedgeSplit(n0, n1, f);
        const double a0 = a[0], a1 = a[1];
        const Eigen::Vector3d normal_part = a0 * n0 + a1 * n1;
        const Eigen::Vector3d rest = total - normal_part;
        state.fingers[0].force -= a0 * n0 + 0.5 * rest;
        state.fingers[1].force -= a1 * n1 + 0.5 * rest;
        normal = std::max(a0, 0.0) + std::max(a1, 0.0);
        if (a0 < 0.0 && a1 < 0.0) normal = -1.0;
        tangential = f - normal_part;
        break;
      }
    }
    // the next step: release a pulling contact, let a sticking one slip past mu_s
    if (normal < 0.0 && vc.kind != ContactKind::kPinch) {
      vc.mode = ContactMode::kNone;
      vc.normal_force = 0.0;
      continue;
    }
    vc.normal_force = std::max(normal, 0.0);
    if (vc.mode == ContactMode::kStick) {
      // static friction gives way when the hold needs more than mu_s N
      if (tangential.norm() > cm.mu_s * vc.normal_force) {
        vc.mode = ContactMode::kSlide;
      } else {
        for (int k = 0; k < 2; ++k) {
          if (vc.mask >> k & 1) ++state.fingers[k].num_sticking;
        }
      }
    } else if (cm.mu_s > 0.0 && vc.normal_force > 0.0) {
      // a slide that friction brought to rest (or reversed) within the step sticks
      const Eigen::Vector3d slip =
          TangentPart(vc, state.v.segment<3>(3 * i) + state.dv.segment<3>(3 * i) - cm.velocity);
      if (slip.norm() < kStickSpeed || slip.dot(vc.slip) < 0.0) vc.mode = ContactMode::kStick;
    }
  }
}

}  // namespace internal
}  // namespace fabric::sim
