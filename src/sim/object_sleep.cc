#include "sim/object_sleep.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace mearm::sim {

namespace {

// How much heavier a sleeper is: an awake object of the same mass resting on
// it moves it by less than 1e-10 m in a step (and it is put back after each).
constexpr double kSleeperMassScale = 1e6;

// The highest contact bit no geom uses (0 when all 32 are taken: then
// SleepOptions::piles cannot be had, and piles sleep and wake whole).
int FreeContactBit(const mjModel* m) {
  unsigned used = 0;
  for (int g = 0; g < m->ngeom; ++g) used |= static_cast<unsigned>(m->geom_contype[g] | m->geom_conaffinity[g]);
  for (int bit = 30; bit >= 0; --bit) {
    if (!(used & (1u << bit))) return 1 << bit;
  }
  return 0;
}

}  // namespace

bool AtRest(const mjtNum* v, const SleepOptions& options) {
  const double v2 = options.rest_speed_m_s * options.rest_speed_m_s;
  const double w2 = options.rest_spin_rad_s * options.rest_spin_rad_s;
  return v[0] * v[0] + v[1] * v[1] + v[2] * v[2] < v2 && v[3] * v[3] + v[4] * v[4] + v[5] * v[5] < w2;
}

ObjectSleep::ObjectSleep(mjModel* m, const SleepOptions& options) : options_(options) {
  std::vector<bool> is_object_body(m->nbody, false);
  for (int b = 1; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    if (!name || std::string(name).rfind("obj", 0) != 0) continue;
    if (m->body_jntnum[b] != 1 || m->jnt_type[m->body_jntadr[b]] != mjJNT_FREE) continue;
    Object o;
    o.body = b;
    o.dof = m->jnt_dofadr[m->body_jntadr[b]];
    o.qpos = m->jnt_qposadr[m->body_jntadr[b]];
    for (int g = m->body_geomadr[b]; g < m->body_geomadr[b] + m->body_geomnum[b]; ++g) {
      if (!m->geom_contype[g] && !m->geom_conaffinity[g]) continue;
      o.geoms.push_back(g);
      o.contype.push_back(m->geom_contype[g]);
      o.conaffinity.push_back(m->geom_conaffinity[g]);
    }
    if (o.geoms.empty()) continue;
    o.mass = m->body_mass[b];
    for (int k = 0; k < 3; ++k) o.inertia[k] = m->body_inertia[3 * b + k];
    is_object_body[b] = true;
    objects_.push_back(o);
  }
  subtree_mass_.assign(m->body_subtreemass, m->body_subtreemass + m->nbody);
  free_bit_ = FreeContactBit(m);
  UsePiles(m, options.piles);
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    const bool collides = m->geom_contype[g] || m->geom_conaffinity[g];
    if (collides && !is_object_body[b] && m->body_weldid[b] != 0) movers_.push_back(g);
  }
}

bool ObjectSleep::Near(const mjModel* m, const mjData* d, const Object& o, int geom, double margin_m) const {
  for (int g : o.geoms) {
    const mjtNum* a = d->geom_xpos + 3 * g;
    const mjtNum* b = d->geom_xpos + 3 * geom;
    const double reach = m->geom_rbound[g] + m->geom_rbound[geom] + margin_m;
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    if (dx * dx + dy * dy + dz * dz < reach * reach) return true;
  }
  return false;
}

bool ObjectSleep::NearObject(const mjModel* m, const mjData* d, const Object& a, const Object& b) const {
  for (int g : b.geoms) {
    if (Near(m, d, a, g, options_.wake_margin_m)) return true;
  }
  return false;
}

void ObjectSleep::TouchableSleepers(const mjModel* m, const mjData* d, std::vector<int>* out) const {
  out->clear();
  if (!sleeper_bit_) return;
  constexpr double kReachInAStepM = 0.004;
  awake_.clear();
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (!objects_[i].asleep) awake_.push_back(static_cast<int>(i));
  }
  for (const Object& sleeper : objects_) {
    if (!sleeper.asleep) continue;
    bool touchable = false;
    for (int a : awake_) {
      if (touchable) break;
      for (int g : objects_[a].geoms) {
        for (int h : sleeper.geoms) {
          touchable = touchable || Near(m, d, sleeper, g, kReachInAStepM + m->geom_margin[g] + m->geom_margin[h]);
        }
      }
    }
    if (touchable) out->push_back(sleeper.body);
  }
}

// With piles, awake objects touch sleepers by the free bit (a sleeper's
// contype is that bit alone); without, nothing touches a sleeper.
void ObjectSleep::UsePiles(mjModel* m, bool on) {
  sleeper_bit_ = on ? free_bit_ : 0;
  for (Object& o : objects_) {
    for (std::size_t k = 0; k < o.geoms.size(); ++k) m->geom_conaffinity[o.geoms[k]] = o.conaffinity[k] | sleeper_bit_;
  }
}

bool ObjectSleep::NearAnchor(const mjData* d, const Object& o) const {
  const mjtNum* q = d->qpos + o.qpos;
  const double dx = q[0] - o.anchor[0], dy = q[1] - o.anchor[1], dz = q[2] - o.anchor[2];
  if (dx * dx + dy * dy + dz * dz > options_.jitter_drift_m * options_.jitter_drift_m) return false;
  // The angle between two unit quaternions: 2 acos |<q, a>|.
  const double dot = std::abs(q[3] * o.anchor[3] + q[4] * o.anchor[4] + q[5] * o.anchor[5] + q[6] * o.anchor[6]);
  return 2.0 * std::acos(std::min(1.0, dot)) < options_.jitter_turn_rad;
}

void ObjectSleep::Sleep(mjModel* m, mjData* d, Object* o) {
  o->asleep = true;
  for (int k = 0; k < 7; ++k) o->qpos_rest[k] = d->qpos[o->qpos + k];
  for (int k = 0; k < 6; ++k) d->qvel[o->dof + k] = 0.0;
  for (int g : o->geoms) {
    m->geom_contype[g] = sleeper_bit_;  // touched by awake objects only
    m->geom_conaffinity[g] = 0;
  }
  SetMassScale(m, o, sleeper_bit_ ? kSleeperMassScale : 1.0);
  // Carry its weight at the centre of mass: no acceleration while asleep.
  for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * o->body + k] = -m->body_mass[o->body] * m->opt.gravity[k];
}

void ObjectSleep::Wake(mjModel* m, mjData* d, Object* o) {
  o->asleep = false;
  o->rest_s = o->jitter_s = 0.0;
  std::copy(d->qpos + o->qpos, d->qpos + o->qpos + 7, o->anchor);
  for (std::size_t k = 0; k < o->geoms.size(); ++k) {
    m->geom_contype[o->geoms[k]] = o->contype[k];
    m->geom_conaffinity[o->geoms[k]] = o->conaffinity[k] | sleeper_bit_;
  }
  SetMassScale(m, o, 1.0);
  for (int k = 0; k < 6; ++k) d->xfrc_applied[6 * o->body + k] = 0.0;
}

// A body's mass and inertia times `scale`, and the subtree masses above it
// with it (MuJoCo divides by them for the subtrees' centres of mass, the
// reference points of its spatial algebra: left at the model's, a sleeper's
// would lie a million times its distance from the origin away). The subtree
// masses are the model's own plus what the heavier sleepers add, so they
// come back exactly when everyone is awake.
void ObjectSleep::SetMassScale(mjModel* m, Object* o, double scale) {
  o->mass_scale = scale;
  m->body_mass[o->body] = o->mass * scale;
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * o->body + k] = o->inertia[k] * scale;
  for (int b = o->body;; b = m->body_parentid[b]) {
    double extra = 0.0;
    for (const Object& other : objects_) {
      bool below = false;
      for (int a = other.body;; a = m->body_parentid[a]) {
        below = below || a == b;
        if (a == 0) break;
      }
      if (below) extra += other.mass * (other.mass_scale - 1.0);
    }
    m->body_subtreemass[b] = subtree_mass_[b] + extra;
    if (b == 0) break;
  }
}

// Flat on a plane: three contact points or more, each within 0.1 mm of it
// (a cylinder or a box standing on the table; a ball, a tilted cylinder or
// anything above the table does not count).
bool ObjectSleep::StandsOnAPlane(const mjModel* m, const mjData* d, const Object& o) const {
  constexpr double kWithinM = 1e-4;
  mjContact contacts[mjMAXCONPAIR];
  int touching = 0;
  for (int p = 0; p < m->ngeom; ++p) {
    if (m->geom_type[p] != mjGEOM_PLANE || m->body_weldid[m->geom_bodyid[p]] != 0) continue;
    for (int g : o.geoms) {
      mjfCollision collide = mjCOLLISIONFUNC[mjGEOM_PLANE][m->geom_type[g]];
      if (!collide) continue;
      const int n = collide(m, d, contacts, p, g, kWithinM);
      for (int c = 0; c < n; ++c) {
        if (std::abs(contacts[c].dist) > kWithinM) return false;  // sunk into it
        ++touching;
      }
    }
  }
  return touching >= 3;
}

// Another object, or any colliding geom that is not a plane, within 1 mm
// (MuJoCo's own collision test, where the bounding spheres come that near);
// the pads within the wake margin.
bool ObjectSleep::TouchesAnother(const mjModel* m, const mjData* d, const Object& o) const {
  constexpr double kWithinM = 1e-3;
  mjContact contacts[mjMAXCONPAIR];
  for (int g = 0; g < m->ngeom; ++g) {
    const bool collides = m->geom_contype[g] || m->geom_conaffinity[g];
    if (!collides || m->geom_bodyid[g] == o.body || m->geom_type[g] == mjGEOM_PLANE) continue;
    if (!Near(m, d, o, g, kWithinM)) continue;
    for (int own : o.geoms) {
      const bool in_order = m->geom_type[own] <= m->geom_type[g];
      const int g1 = in_order ? own : g, g2 = in_order ? g : own;
      mjfCollision collide = mjCOLLISIONFUNC[m->geom_type[g1]][m->geom_type[g2]];
      if (!collide || collide(m, d, contacts, g1, g2, kWithinM) > 0) return true;  // no test: say it touches
    }
  }
  for (int g : movers_) {
    if (Near(m, d, o, g, options_.wake_margin_m)) return true;
  }
  return false;
}

std::vector<int> ObjectSleep::StandingStill(const mjModel* m, mjData* d) const {
  std::vector<int> out;
  if (!options_.enabled) return out;
  mj_kinematics(m, d);  // the poses the scene gave: positions only, nothing else touched
  for (const Object& o : objects_) {
    const mjtNum* v = d->qvel + o.dof;
    const mjtNum* q = d->qpos + o.qpos;
    const bool still = std::all_of(v, v + 6, [](mjtNum x) { return x == 0.0; }) &&
                       std::all_of(q, q + 7, [](mjtNum x) { return std::isfinite(x); });
    if (!o.asleep && still && StandsOnAPlane(m, d, o) && !TouchesAnother(m, d, o)) out.push_back(o.body);
  }
  return out;
}

void ObjectSleep::SleepNow(mjModel* m, mjData* d, int body) {
  for (Object& o : objects_) {
    if (o.body == body && !o.asleep && options_.enabled) Sleep(m, d, &o);
  }
}

void ObjectSleep::BeforeStep(mjModel* m, mjData* d) {
  if (!options_.enabled) return;
  // Wake any sleeper that something moving has come near: the arm's pads or
  // an awake object not at rest; with piles, one that merely rests on it is
  // held up by it. Without piles a sleeper holds nothing up, so whatever
  // sleeps near any awake object wakes, and whatever sleeps near those (a
  // pile wakes whole).
  const auto wakes_others = [&](const Object& o) { return !o.asleep && (o.moving || !sleeper_bit_); };
  wakers_.clear();
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (wakes_others(objects_[i])) wakers_.push_back(static_cast<int>(i));
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      Object& o = objects_[i];
      if (!o.asleep) continue;
      bool wake = false;
      for (int g : movers_) wake = wake || Near(m, d, o, g, options_.wake_margin_m);
      for (std::size_t w = 0; w < wakers_.size() && !wake; ++w) wake = NearObject(m, d, o, objects_[wakers_[w]]);
      if (!wake) continue;
      Wake(m, d, &o), changed = true;
      if (wakes_others(o)) wakers_.push_back(static_cast<int>(i));
    }
    if (sleeper_bit_) break;  // a woken sleeper is at rest: it wakes nobody before it moves
  }
}

void ObjectSleep::AfterStep(mjModel* m, mjData* d, int base_steps) {
  if (!options_.enabled) return;
  const double dt = m->opt.timestep * base_steps;
  for (Object& o : objects_) {
    const mjtNum* v = d->qvel + o.dof;
    if (o.asleep) {
      for (int k = 0; k < 7; ++k) d->qpos[o.qpos + k] = o.qpos_rest[k];
      for (int k = 0; k < 6; ++k) d->qvel[o.dof + k] = 0.0;
      continue;
    }
    const bool resting = AtRest(v, options_);
    o.rest_s = resting ? o.rest_s + dt : 0.0;
    o.jitter_s = sleeper_bit_ && NearAnchor(d, o) ? o.jitter_s + dt : 0.0;
    if (o.jitter_s == 0.0) std::copy(d->qpos + o.qpos, d->qpos + o.qpos + 7, o.anchor);
    // Trembling in place long enough is rest: it moves nothing near it (two
    // tremblers side by side in a pile would otherwise keep each other awake
    // for ever).
    o.moving = !resting && o.jitter_s < options_.jitter_time_s;
  }
  // An object that has rested long enough sleeps unless something moves
  // near it: the pads, or an awake object not at rest (it would be woken
  // again at once). Without piles only whole groups sleep: none next to an
  // awake object that is not ready too (it would lose its support).
  auto ready = [&](const Object& o) {
    const bool trembles_in_place = sleeper_bit_ && o.jitter_s >= options_.jitter_time_s;
    if (o.asleep || (o.rest_s < options_.rest_time_s && !trembles_in_place)) return false;
    for (int g : movers_) {
      if (Near(m, d, o, g, options_.wake_margin_m)) return false;
    }
    return true;
  };
  std::vector<char>& ok = ready_;  // kept between steps: no allocation per step
  ok.assign(objects_.size(), 0);
  for (std::size_t i = 0; i < objects_.size(); ++i) ok[i] = ready(objects_[i]);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      if (!ok[i]) continue;
      for (std::size_t j = 0; j < objects_.size(); ++j) {
        const Object& other = objects_[j];
        const bool blocks = j != i && !other.asleep && (sleeper_bit_ ? other.moving : !ok[j]);
        if (blocks && NearObject(m, d, objects_[i], other)) {
          ok[i] = false, changed = true;
          break;
        }
      }
    }
    if (sleeper_bit_) break;
  }
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (ok[i]) Sleep(m, d, &objects_[i]);
  }
}

void ObjectSleep::Configure(mjModel* m, mjData* d, const SleepOptions& options) {
  for (Object& o : objects_) {
    if (o.asleep) Wake(m, d, &o);
    o.rest_s = o.jitter_s = 0.0;
    o.moving = false;
  }
  options_ = options;
  UsePiles(m, options.piles);
}

std::vector<int> ObjectSleep::object_bodies() const {
  std::vector<int> out;
  for (const Object& o : objects_) out.push_back(o.body);
  return out;
}

void ObjectSleep::AwakeBodies(std::vector<int>* out) const {
  out->clear();
  for (const Object& o : objects_) {
    if (!o.asleep) out->push_back(o.body);
  }
}

int ObjectSleep::asleep_count() const {
  int n = 0;
  for (const Object& o : objects_) n += o.asleep ? 1 : 0;
  return n;
}

}  // namespace mearm::sim
