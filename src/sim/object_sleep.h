#pragma once
/// @file
/// Sleeping of resting objects, as Bullet, PhysX and Box2D do it (MuJoCo
/// 2.2.2 has none): an object that has been at rest for a while, with nothing
/// moving near it, leaves the contact solver until something comes near
/// again. While asleep it is held exactly where it came to rest (its contacts
/// off, its weight carried); it wakes, at rest, before anything can touch it.
/// Objects resting together fall asleep together and wake together, so a pile
/// in a bin never loses the support of a sleeping neighbour.
///
/// With SleepOptions::piles a sleeper holds up what rests on it instead (it
/// keeps its contacts with awake objects and is made a million times
/// heavier): objects sleep one at a time, and only something moving wakes
/// them, so a pile wakes where an object lands on it, not whole.

#include <vector>

#include <mujoco/mujoco.h>

namespace mearm::sim {

struct SleepOptions {
  bool enabled = true;
  double rest_speed_m_s = 1e-3;   ///< at rest: centre slower than this …
  double rest_spin_rad_s = 0.05;  ///< … and turning slower than this …
  double rest_time_s = 0.2;       ///< … for this long,
  /// or (with piles) the centre within this of where it was and turned less than
  /// jitter_turn_rad from it for jitter_time_s: at rest though it trembles
  /// (a cylinder leaning in a pile can rock in place for ever, above the
  /// speeds above, going nowhere).
  double jitter_drift_m = 5e-4;
  double jitter_turn_rad = 0.035;
  double jitter_time_s = 0.8;
  /// Bounding spheres closer than this wake a sleeper: more than anything
  /// here moves in one 2 ms step (a thrown object moves 0.4 cm at 2 m/s).
  double wake_margin_m = 0.015;
  /// While every object sleeps and the gripper is still, take two base steps
  /// as one (Twin::IdleStride). Off: sleeping alone, every step the base one.
  bool merge_idle_steps = true;
  /// Sleepers hold up awake objects (see the file's note), and trembling in
  /// place (the jitter_* fields) counts as rest. Off: the rules above alone
  /// (whole groups sleep and wake; the default before issue 16).
  bool piles = true;
  /// Step a model of the scene without the sleepers whenever one can stand
  /// in (reduced_stepping.h): the same physics, less work. Off: the full
  /// model every step.
  bool step_without_sleepers = true;
  /// Objects still at the first step, standing flat on a plane and touching
  /// nothing else (ObjectSleep::StandingStill), settle each alone (Twin:
  /// ReducedStepping::Settle, the rules above) and sleep from the start, as
  /// Bullet's and PhysX's bodies can. Off: they settle into the table
  /// together (0.2 s of every object in the solver: a tenth of a paper12
  /// trial's cost).
  bool start_resting = true;
};

/// A free joint's six velocities (linear, angular) below `options`' rest
/// speeds: at rest for this step.
bool AtRest(const mjtNum* qvel, const SleepOptions& options);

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
  int object_count() const { return static_cast<int>(objects_.size()); }
  bool all_asleep() const { return !objects_.empty() && asleep_count() == static_cast<int>(objects_.size()); }
  bool enabled() const { return options_.enabled; }
  bool merges_idle_steps() const { return options_.merge_idle_steps; }
  bool steps_without_sleepers() const { return options_.step_without_sleepers; }
  /// With piles: the sleepers an awake object may touch in the next step
  /// (bounding spheres closer than their margins and 4 mm, more than
  /// anything here moves in a step), in model order. Without piles, none.
  void TouchableSleepers(const mjModel* m, const mjData* d, std::vector<int>* out) const;
  /// The awake objects, still (every velocity zero), standing flat on a
  /// plane (three contact points or more within 0.1 mm of it) and touching
  /// nothing else, in model order (none when sleeping is off). Runs
  /// mj_kinematics on `d` (positions only).
  std::vector<int> StandingStill(const mjModel* m, mjData* d) const;
  /// Puts an awake object to sleep where it is now (nothing when off).
  void SleepNow(mjModel* m, mjData* d, int body);
  const SleepOptions& options() const { return options_; }
  /// Every object's body, and those awake now, in model order.
  std::vector<int> object_bodies() const;
  void AwakeBodies(std::vector<int>* out) const;

 private:
  struct Object {
    int body = -1, dof = -1, qpos = -1;
    std::vector<int> geoms;
    std::vector<int> contype, conaffinity;  // the geoms' own, restored on waking
    double mass = 0.0, inertia[3] = {};     // the body's own, restored on waking
    double mass_scale = 1.0;                // now (SetMassScale)
    double qpos_rest[7] = {};
    double rest_s = 0.0;
    double anchor[7] = {};  // the pose it trembles about, and for how long
    double jitter_s = 0.0;
    bool asleep = false;
    bool moving = false;  // awake, not at rest nor trembling in place: wakes sleepers it comes near
  };
  bool Near(const mjModel* m, const mjData* d, const Object& o, int geom, double margin_m) const;
  bool NearObject(const mjModel* m, const mjData* d, const Object& a, const Object& b) const;
  bool NearAnchor(const mjData* d, const Object& o) const;
  void UsePiles(mjModel* m, bool on);
  void SetMassScale(mjModel* m, Object* o, double scale);
  bool StandsOnAPlane(const mjModel* m, const mjData* d, const Object& o) const;
  bool TouchesAnother(const mjModel* m, const mjData* d, const Object& o) const;
  void Sleep(mjModel* m, mjData* d, Object* o);
  void Wake(mjModel* m, mjData* d, Object* o);

  SleepOptions options_;
  std::vector<Object> objects_;
  std::vector<int> movers_;  // colliding geoms of moving bodies that are not objects (the pads)
  std::vector<double> subtree_mass_;  // the model's body_subtreemass
  int free_bit_ = 0;     // a contact bit no geom of the model uses
  int sleeper_bit_ = 0;  // with piles, free_bit_: awake objects touch sleepers by it; else 0
  std::vector<char> ready_;
  std::vector<int> wakers_;          // BeforeStep's, kept between steps: no allocation per step
  mutable std::vector<int> awake_;  // TouchableSleepers', likewise
};

}  // namespace mearm::sim
