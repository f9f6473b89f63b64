// sdk::Host: the only way a plugin object reaches the kernel (DESIGN.md §3 "Services").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "choreo/sdk/export.h"
#include "choreo/sdk/geometry.h"
#include "choreo/sdk/params.h"

namespace choreo::sdk {

class Object;
struct CharacterModel;

/// Severity of a log line.
enum class LogLevel : int { kDebug, kInfo, kWarning, kError };

/// A small, fast, seedable random stream (SplitMix64). Each object gets its own, seeded from the
/// world seed and the object's name, so adding an object never changes another's numbers.
class RandomStream {
 public:
  explicit RandomStream(uint64_t seed = 0) : state_(seed) {}
  /// The next 64 random bits.
  uint64_t NextU64() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// The raw state (saved by objects that keep their stream in aux state).
  uint64_t state() const { return state_; }
  void set_state(uint64_t s) { state_ = s; }

 private:
  uint64_t state_;
};

/// Services for one object; the pointer passed to `create` stays valid for the object's life.
class CHOREO_SDK_API Host {
 public:
  virtual ~Host();
  /// Writes one line to the kernel's log, prefixed with the object's name.
  virtual void Log(LogLevel level, std::string_view message) = 0;
  /// The world's geometry service.
  virtual GeometryService& Geometry() = 0;
  /// This object's seed (world seed mixed with the object's name).
  virtual uint64_t Seed() const = 0;
  /// The scene's name of this object.
  virtual const std::string& Name() const = 0;
  /// The object an OBJECT parameter refers to, or nullptr when it is not (yet) created. Objects
  /// are created in scene order, so a reference to an earlier object resolves inside `create`.
  virtual Object* Lookup(const ObjectRef& ref) = 0;
  /// The world's gravity, m/s².
  virtual glm::dvec3 Gravity() const = 0;
  /// The world's time step, s.
  virtual double TimeStep() const = 0;
  /// The kernel's character import service: reads an MJCF file with MuJoCo's own parser into
  /// `out` (validated). The error names the file and passes MuJoCo's message on. Hosts built
  /// without MuJoCo return an error saying so.
  virtual Status ImportCharacter(std::string_view path, CharacterModel& out);
};

}  // namespace choreo::sdk
