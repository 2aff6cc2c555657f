#include "sim/object_sleep.h"

#include <cmath>
#include <string>

namespace mearm::sim {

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
    is_object_body[b] = true;
    objects_.push_back(o);
  }
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    const bool collides = m->geom_contype[g] || m->geom_conaffinity[g];
    if (collides && !is_object_body[b] && m->body_weldid[b] != 0) movers_.push_back(g);
  }
}

bool ObjectSleep::Near(const mjModel* m, const mjData* d, const Object& o, int geom) const {
  for (int g : o.geoms) {
    const mjtNum* a = d->geom_xpos + 3 * g;
    const mjtNum* b = d->geom_xpos + 3 * geom;
    const double reach = m->geom_rbound[g] + m->geom_rbound[geom] + options_.wake_margin_m;
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    if (dx * dx + dy * dy + dz * dz < reach * reach) return true;
  }
  return false;
}

bool ObjectSleep::NearObject(const mjModel* m, const mjData* d, const Object& a, const Object& b) const {
  for (int g : b.geoms) {
    if (Near(m, d, a, g)) return true;
  }
  return false;
}

void ObjectSleep::Sleep(mjModel* m, mjData* d, Object* o) {
  o->asleep = true;
  for (int k = 0; k < 7; ++k) o->qpos_rest[k] = d->qpos[o->qpos + k];
  for (int k = 0; k < 6; ++k) d->qvel[o->dof + k] = 0.0;
  for (int g : o->geoms) m->geom_contype[g] = m->geom_conaffinity[g] = 0;
  // Carry its weight at the centre of mass: no acceleration while asleep.
  for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * o->body + k] = -m->body_mass[o->body] * m->opt.gravity[k];
}

void ObjectSleep::Wake(mjModel* m, mjData* d, Object* o) {
  o->asleep = false;
  o->rest_s = 0.0;
  for (std::size_t k = 0; k < o->geoms.size(); ++k) {
    m->geom_contype[o->geoms[k]] = o->contype[k];
    m->geom_conaffinity[o->geoms[k]] = o->conaffinity[k];
  }
  for (int k = 0; k < 6; ++k) d->xfrc_applied[6 * o->body + k] = 0.0;
}

void ObjectSleep::BeforeStep(mjModel* m, mjData* d) {
  if (!options_.enabled) return;
  // Wake any sleeper that something awake has come near, then whatever
  // sleeps near the ones just woken (a pile wakes whole).
  for (bool changed = true; changed;) {
    changed = false;
    for (Object& o : objects_) {
      if (!o.asleep) continue;
      bool wake = false;
      for (int g : movers_) wake = wake || Near(m, d, o, g);
      for (const Object& other : objects_) wake = wake || (!other.asleep && NearObject(m, d, o, other));
      if (wake) Wake(m, d, &o), changed = true;
    }
  }
}

void ObjectSleep::AfterStep(mjModel* m, mjData* d, int base_steps) {
  if (!options_.enabled) return;
  const double dt = m->opt.timestep * base_steps;
  const double v2 = options_.rest_speed_m_s * options_.rest_speed_m_s;
  const double w2 = options_.rest_spin_rad_s * options_.rest_spin_rad_s;
  std::vector<char>& ready = ready_;  // kept between steps: no allocation per step
  ready.assign(objects_.size(), 0);
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    Object& o = objects_[i];
    const mjtNum* v = d->qvel + o.dof;
    if (o.asleep) {
      for (int k = 0; k < 7; ++k) d->qpos[o.qpos + k] = o.qpos_rest[k];
      for (int k = 0; k < 6; ++k) d->qvel[o.dof + k] = 0.0;
      continue;
    }
    const bool resting = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] < v2 && v[3] * v[3] + v[4] * v[4] + v[5] * v[5] < w2;
    o.rest_s = resting ? o.rest_s + dt : 0.0;
    if (o.rest_s < options_.rest_time_s) continue;
    bool near_mover = false;
    for (int g : movers_) near_mover = near_mover || Near(m, d, o, g);
    ready[i] = !near_mover;
  }
  // Only whole groups fall asleep: none next to an awake object that is not
  // ready too (it would wake them again at once, or lose its support).
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      if (!ready[i]) continue;
      for (std::size_t j = 0; j < objects_.size(); ++j) {
        if (j != i && !objects_[j].asleep && !ready[j] && NearObject(m, d, objects_[i], objects_[j])) {
          ready[i] = false, changed = true;
          break;
        }
      }
    }
  }
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (ready[i]) Sleep(m, d, &objects_[i]);
  }
}

void ObjectSleep::Configure(mjModel* m, mjData* d, const SleepOptions& options) {
  for (Object& o : objects_) {
    if (o.asleep) Wake(m, d, &o);
    o.rest_s = 0.0;
  }
  options_ = options;
}

int ObjectSleep::asleep_count() const {
  int n = 0;
  for (const Object& o : objects_) n += o.asleep ? 1 : 0;
  return n;
}

}  // namespace mearm::sim
