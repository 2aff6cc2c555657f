#pragma once
/// @file
/// Sleeping of resting objects, as Bullet, PhysX and Box2D do it (MuJoCo
/// 2.2.2 has none): an object that has been at rest for a while, with nothing
/// moving near it, leaves the contact solver until something comes near
/// again. While asleep it is held exactly where it came to rest (its contacts
/// off, its weight carried); it wakes, at rest, before anything can touch it.
/// Objects resting together fall asleep together and wake together, so a pile
/// in a bin never loses the support of a sleeping neighbour.

#include <vector>

#include <mujoco/mujoco.h>

namespace mearm::sim {

struct SleepOptions {
  bool enabled = true;
  double rest_speed_m_s = 1e-3;   ///< at rest: centre slower than this …
  double rest_spin_rad_s = 0.05;  ///< … and turning slower than this …
  double rest_time_s = 0.2;       ///< … for this long
  /// Bounding spheres closer than this wake a sleeper: more than anything
  /// here moves in one 2 ms step (a thrown object moves 0.4 cm at 2 m/s).
  double wake_margin_m = 0.015;
  /// While every object sleeps and the gripper is still, take two base steps
  /// as one (Twin::IdleStride). Off: sleeping alone, every step the base one.
  bool merge_idle_steps = true;
};

/// The free bodies named obj* of a model, asleep or awake. Call BeforeStep
/// and AfterStep around every mj_step.
class ObjectSleep {
 public:
  ObjectSleep(mjModel* m, const SleepOptions& options);
  void BeforeStep(mjModel* m, mjData* d);
  /// After a step `base_steps` times the model's timestep long.
  void AfterStep(mjModel* m, mjData* d, int base_steps = 1);
  /// Wakes every object (and stops putting them to sleep when disabled).
  void Configure(mjModel* m, mjData* d, const SleepOptions& options);
  int asleep_count() const;
  bool all_asleep() const { return !objects_.empty() && asleep_count() == static_cast<int>(objects_.size()); }
  bool enabled() const { return options_.enabled; }
  bool merges_idle_steps() const { return options_.merge_idle_steps; }

 private:
  struct Object {
    int body = -1, dof = -1, qpos = -1;
    std::vector<int> geoms;
    std::vector<int> contype, conaffinity;  // the geoms' own, restored on waking
    double qpos_rest[7] = {};
    double rest_s = 0.0;
    bool asleep = false;
  };
  bool Near(const mjModel* m, const mjData* d, const Object& o, int geom) const;
  bool NearObject(const mjModel* m, const mjData* d, const Object& a, const Object& b) const;
  void Sleep(mjModel* m, mjData* d, Object* o);
  void Wake(mjModel* m, mjData* d, Object* o);

  SleepOptions options_;
  std::vector<Object> objects_;
  std::vector<int> movers_;  // colliding geoms of moving bodies that are not objects (the pads)
  std::vector<char> ready_;
};

}  // namespace mearm::sim
