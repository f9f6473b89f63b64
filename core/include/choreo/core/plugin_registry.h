// PluginRegistry: finds plugin files, loads them with dlopen, validates their descriptors and
// keeps every factory by full id (STYLE.md §2 "How the host loads a plugin").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "choreo/sdk/plugin_abi.h"
#include "choreo/sdk/status.h"

namespace choreo::core {

/// One factory known to the registry.
struct FactoryInfo {
  std::string id;              ///< "choreo.spring_mesh.snake"
  std::string plugin;          ///< "choreo.spring_mesh"
  std::string plugin_version;  ///< the plugin's semver
  std::string file;            ///< the file it came from ("<builtin>" for in-process factories)
  const ChoreoFactory* factory = nullptr;  ///< owned by the plugin image, valid while loaded
};

/// One line of the load log: a candidate file and what happened to it.
struct LoadRecord {
  std::string file;
  bool loaded = false;
  std::string detail;  ///< "3 factories" or the reason for rejection
};

/// Loaded plugins. Not thread-safe; used during set-up. Plugin images stay loaded for the life of
/// the registry (objects created from them must be destroyed first).
class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// The process-wide registry, filled from DefaultSearchPath() on first use.
  static PluginRegistry& Global();

  /// CHOREO_PLUGIN_PATH entries (':'-separated folders or files), then the plugin folder of the
  /// build tree and of the install tree next to libchoreo_core.so.
  static std::vector<std::string> DefaultSearchPath();

  /// Loads every `*.so` in each folder (and each file named directly). Never throws; each
  /// candidate gets a LoadRecord.
  void LoadSearchPath(const std::vector<std::string>& entries);

  /// Loads one plugin file; the error names the file and the reason.
  sdk::Status LoadFile(const std::string& path);

  /// Registers the factories of a descriptor linked into the process (tests, the conformance
  /// kit's reference systems). `origin` stands in for the file name in messages.
  sdk::Status RegisterBuiltin(const ChoreoPluginDescriptor* descriptor, const std::string& origin);

  /// The factory with this id, or an error that suggests the nearest id and lists rejected files.
  sdk::Result<const FactoryInfo*> Find(const std::string& id) const;

  /// All factories, sorted by id.
  std::vector<const FactoryInfo*> Factories() const;
  /// Every candidate seen so far, in order.
  const std::vector<LoadRecord>& load_log() const { return log_; }

  /// Checks a descriptor's prefix and contents; the error names both values of any mismatch.
  static sdk::Status CheckDescriptor(const ChoreoPluginDescriptor* d, const std::string& file);

 private:
  sdk::Status Register(const ChoreoPluginDescriptor* d, const std::string& file);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<LoadRecord> log_;
};

/// The Levenshtein-nearest candidate to `word`, or "" when none is close enough to suggest.
std::string NearestName(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace choreo::core
