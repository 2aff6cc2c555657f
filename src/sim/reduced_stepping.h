#pragma once
/// @file
/// Stepping a scene without its sleeping objects. MuJoCo 2.2.2 cannot take
/// degrees of freedom out of a compiled model, and carries every free body's
/// six through every stage of a step, asleep or not (about 1 µs an object a
/// step, where the arm alone costs 7). A reduced model is the same scene
/// with the objects taken out and k stand-ins (proxies, k = 0..kMaxProxies)
/// for the objects awake now: the state of the arm and of the awake objects
/// goes into it before a step and comes back after, so the full model's
/// mjData stays the one truth. Sleepers are held still and touch nothing
/// (ObjectSleep), so nothing they do is lost; with SleepOptions::piles
/// sleepers hold up awake objects, and those an awake object may touch are
/// in the reduced model as fixed bodies (a sleeper is a million times
/// heavier there, and put back after every step).
///
/// What comes back after a reduced step: time, qpos, qvel, qacc and its warm
/// start, act, the warnings, and the positions and orientations of bodies,
/// geoms, sites, cameras and lights (as mj_step leaves them: at the step's
/// start). Not: contacts, constraint rows, sensors, actuator forces; call
/// mj_forward on the full model for those.

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/object_sleep.h"

namespace mearm::sim {

class ReducedStepping {
 public:
  /// Stand-ins for awake objects (free bodies), and for sleepers an awake
  /// object may touch (bodies fixed where the sleeper sleeps, touched as it
  /// is: its contact parameters and its inverse weight for the solver).
  /// Twelve: a pile a drop wakes in a bin (at 72 objects, six left those
  /// steps to the full model, and the trial cost twice as much).
  static constexpr int kMaxProxies = 12;
  static constexpr int kMaxStaticProxies = 12;
  /// Each k is compiled with as few fixed stand-ins as the touchable
  /// sleepers need, of these counts: a stand-in costs a body every step.
  static constexpr int kStaticSizes[] = {0, 3, kMaxStaticProxies};

  /// `xml` is the scene's MJCF text with every file path absolute; `objects`
  /// the full model's object bodies (ObjectSleep's). Compiles nothing yet.
  ReducedStepping(std::string xml, const mjModel* full, std::vector<int> objects);
  ~ReducedStepping();
  ReducedStepping(const ReducedStepping&) = delete;
  ReducedStepping& operator=(const ReducedStepping&) = delete;

  /// One step of `full` (its opt, timestep included) with only the `awake`
  /// object bodies in the solver, and the `touchable` sleepers fixed; false
  /// when it cannot be taken reduced (more of either than their proxies, an
  /// object no proxy can stand in for, a scene whose objects cannot be cut
  /// out of its text): then step the full model.
  bool Step(const mjModel* full, mjData* d, const std::vector<int>& awake, const std::vector<int>& touchable);

  /// Steps object `body` alone from its pose in `d` with its velocity zero:
  /// the cell without the other objects, the arm, its controls and time as
  /// `d` holds them, in a scratch copy (nothing in `d` changes), until it
  /// has been at rest by `rest`'s rules (AtRest) for rest.rest_time_s; its
  /// pose then in `qpos_out`.
  /// Objects of one kind standing at one height and orientation settle once
  /// (their parameters, height and orientation the key: a plane is the same
  /// everywhere). False when it does not come to rest within kLongestSettleS,
  /// its pose is not finite, or no model can stand in for it.
  static constexpr double kLongestSettleS = 1.0;
  bool Settle(const mjModel* full, const mjData* d, int body, const SleepOptions& rest, mjtNum qpos_out[7]);

  /// Reduced steps taken, and steps refused, since construction.
  long steps_taken() const { return taken_; }
  long steps_refused() const { return refused_; }
  /// Reduced models compiled from text in this process, by every twin: the
  /// text is the cell's whatever the layout (its objects are cut out, its
  /// stand-ins any object of their kind, its room given after compiling),
  /// so twins of one cell share them.
  static long ModelsCompiled();

 private:
  struct Reduced;
  Reduced* ModelFor(const mjModel* full, int k, int touchable);  // the fewest fixed stand-ins that hold `touchable`
  bool Build(const mjModel* full, int k, int statics, Reduced* r);
  // The scene's text with k proxies and `statics` fixed ones, asking for
  // at most this room (a model is given its room after compiling).
  std::string ReducedXml(int k, int statics, int nconmax, int njmax) const;
  // Reduced models of ended twins, by their text, for the next twin of the
  // scene in this process (its mjData kept: making one costs ~1 ms).
  static std::unique_ptr<Reduced> TakeKept(const std::string& xml);
  static void Keep(std::unique_ptr<Reduced> r);
  static std::map<std::string, std::vector<std::unique_ptr<Reduced>>>& KeptByText();
  bool GrowToFullRoom(const mjModel* full, Reduced* r);
  bool Assign(const mjModel* full, Reduced* r, const std::vector<int>& awake);
  bool AssignStatic(const mjModel* full, const mjData* d, Reduced* r, const std::vector<int>& touchable);

  std::string stripped_xml_;       // the objects cut out; "" when they cannot be
  std::string proxy_template_;     // the first object's body element, as any of its kind (AnyObjectOfItsKind)
  std::string static_template_;    // the same without its joints
  std::vector<int> objects_;
  std::vector<std::unique_ptr<Reduced>> reduced_;  // by k and static size; compiled on first use
  // Settle's: key -> (position change, orientation); none: did not rest
  std::map<std::string, std::optional<std::array<mjtNum, 7>>> settled_;
  long taken_ = 0, refused_ = 0;
};

/// `xml` with every relative file="…" made absolute against `dir`.
std::string AbsoluteFilePaths(const std::string& xml, const std::string& dir);

/// Gives `m` room for `nconmax` contacts and `njmax` constraint rows, and the
/// stack MuJoCo 2.2.2's compiler gives those sizes (or the one it has, if
/// larger): the model its text compiles to with them in its <size>. They
/// only size the mjData made from it, so a text can be compiled asking for
/// little (the compiler makes and clears an mjData of its sizes: 10.8 MB at
/// 1160 rows) when its compiler's test step makes few contacts. A stack
/// past INT_MAX is INT_MAX; a negative size throws std::invalid_argument.
void GiveRoom(mjModel* m, int nconmax, int njmax);

/// Compiles MJCF text whose file paths are absolute (written to a temporary
/// folder, removed after); nullptr with MuJoCo's message in `error` when it
/// cannot, or a model with its warning there. Throws io::WriteError when the
/// text cannot be written (no temporary folder, a full disk).
mjModel* CompileMjcfText(const std::string& xml, std::string* error);

}  // namespace mearm::sim
