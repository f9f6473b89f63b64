// Plugin discovery and loading.
#include "choreo/core/plugin_registry.h"

#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include "choreo/core/log.h"
#include "choreo/sdk/version.h"

namespace choreo::core {

namespace {

bool IsDirectory(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Directory(const std::string& path) {
  size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// where libchoreo_core.so itself lives, so build and install trees need no configured paths
std::string CoreLibraryDirectory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&NearestName), &info) && info.dli_fname) {
    char resolved[4096];
    if (realpath(info.dli_fname, resolved)) return Directory(resolved);
    return Directory(info.dli_fname);
  }
  return ".";
}

std::string DescribeTagDifference(uint64_t plugin, uint64_t host) {
  struct Bit {
    uint64_t mask;
    const char* name;
    const char* on;
    const char* off;
  };
  const Bit bits[] = {
      {CHOREO_TAG_STDLIB_LIBSTDCXX, "stdlib", "libstdc++", "other (libc++?)"},
      {CHOREO_TAG_CXX11_ABI, "cxx11-abi", "on", "off"},
      {CHOREO_TAG_ASSERTS, "asserts", "on", "off"},
      {CHOREO_TAG_SCALAR_DOUBLE, "scalar", "double", "other"},
      {CHOREO_TAG_POINTER_64, "pointers", "64-bit", "32-bit"},
  };
  std::string out;
  for (const Bit& b : bits) {
    if ((plugin & b.mask) != (host & b.mask)) {
      if (!out.empty()) out += ", ";
      out += std::string(b.name) + ": plugin=" + ((plugin & b.mask) ? b.on : b.off) +
             " host=" + ((host & b.mask) ? b.on : b.off);
    }
  }
  uint64_t known = 0;
  for (const Bit& b : bits) known |= b.mask;
  if ((plugin & ~known) != (host & ~known)) {
    if (!out.empty()) out += ", ";
    std::ostringstream s;
    s << "unknown bits: plugin=0x" << std::hex << (plugin & ~known) << " host=0x" << (host & ~known);
    out += s.str();
  }
  return out;
}

bool ValidIdPart(const char* s) {
  if (!s || !*s) return false;
  for (const char* c = s; *c; ++c) {
    if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_' || *c == '.'))
      return false;
  }
  return s[0] != '.' && s[std::strlen(s) - 1] != '.';
}

}  // namespace

std::string NearestName(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::string::npos;
  for (const std::string& c : candidates) {
    // Levenshtein distance, one row at a time
    std::vector<size_t> row(c.size() + 1);
    for (size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= word.size(); ++i) {
      size_t diagonal = row[0];
      row[0] = i;
      for (size_t j = 1; j <= c.size(); ++j) {
        size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (word[i - 1] != c[j - 1])});
        diagonal = up;
      }
    }
    if (row[c.size()] < best_distance) {
      best_distance = row[c.size()];
      best = c;
    }
  }
  // suggest only when at most about a third of the letters differ
  if (best.empty() || best_distance > std::max<size_t>(2, word.size() / 3)) return "";
  return best;
}

struct PluginRegistry::Impl {
  std::map<std::string, FactoryInfo> factories;
  std::map<std::string, std::string> plugin_files;  // plugin name → file
  std::vector<void*> handles;
};

PluginRegistry::PluginRegistry() : impl_(std::make_unique<Impl>()) {}

// images stay mapped until exit: objects and static data of plugins may outlive the registry in
// the Global() case, and unmapping code that registered atexit handlers is unsafe
PluginRegistry::~PluginRegistry() = default;

PluginRegistry& PluginRegistry::Global() {
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry();
    r->LoadSearchPath(DefaultSearchPath());
    return r;
  }();
  return *registry;
}

std::vector<std::string> PluginRegistry::DefaultSearchPath() {
  std::vector<std::string> entries;
  if (const char* env = std::getenv("CHOREO_PLUGIN_PATH")) {
    std::stringstream s(env);
    std::string item;
    while (std::getline(s, item, ':')) {
      if (!item.empty()) entries.push_back(item);
    }
  }
  const std::string lib = CoreLibraryDirectory();
  for (const std::string& dir : {lib + "/../plugins", lib + "/choreo/plugins"}) {
    char resolved[4096];
    if (realpath(dir.c_str(), resolved) && IsDirectory(resolved)) entries.push_back(resolved);
  }
  return entries;
}

void PluginRegistry::LoadSearchPath(const std::vector<std::string>& entries) {
  for (const std::string& entry : entries) {
    if (!IsDirectory(entry)) {
      (void)LoadFile(entry);
      continue;
    }
    std::vector<std::string> files;
    if (DIR* dir = opendir(entry.c_str())) {
      while (dirent* e = readdir(dir)) {
        std::string name = e->d_name;
        if (EndsWith(name, ".so")) files.push_back(entry + "/" + name);
      }
      closedir(dir);
    } else {
      log_.push_back({entry, false, "folder cannot be read: " + std::string(std::strerror(errno))});
    }
    std::sort(files.begin(), files.end());  // load order independent of the file system
    for (const std::string& f : files) (void)LoadFile(f);
  }
}

sdk::Status PluginRegistry::LoadFile(const std::string& path) {
  char resolved_buf[4096];
  const std::string resolved = realpath(path.c_str(), resolved_buf) ? resolved_buf : path;
  for (const LoadRecord& r : log_) {
    if (r.file == resolved && r.loaded) return sdk::Status::Ok();  // already loaded
  }
  auto reject = [&](const std::string& why) {
    log_.push_back({resolved, false, why});
    Log(sdk::LogLevel::kInfo, "plugin candidate " + resolved + ": rejected: " + why);
    return sdk::Status::Error("plugin '" + resolved + "' rejected: " + why);
  };
  void* handle = dlopen(resolved.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    return reject(std::string("cannot be loaded: ") + (err ? err : "unknown dlopen error"));
  }
  auto entry = reinterpret_cast<ChoreoPluginEntryFn>(dlsym(handle, CHOREO_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    dlclose(handle);
    return reject("not a Choreo plugin: it has no '" CHOREO_PLUGIN_ENTRY_SYMBOL "' symbol");
  }
  const ChoreoPluginDescriptor* d = entry();
  sdk::Status ok = CheckDescriptor(d, resolved);
  if (ok.ok()) ok = Register(d, resolved);
  if (!ok.ok()) {
    // keep the image mapped: a descriptor that failed registration may still be referenced
    return reject(ok.message());
  }
  impl_->handles.push_back(handle);
  log_.push_back({resolved, true, std::to_string(d->factory_count) + " factories (" + d->name +
                                      " " + d->version + ")"});
  Log(sdk::LogLevel::kInfo, "plugin candidate " + resolved + ": loaded, " + log_.back().detail);
  return sdk::Status::Ok();
}

sdk::Status PluginRegistry::RegisterBuiltin(const ChoreoPluginDescriptor* d,
                                            const std::string& origin) {
  sdk::Status ok = CheckDescriptor(d, origin);
  if (ok.ok()) ok = Register(d, origin);
  log_.push_back({origin, ok.ok(), ok.ok() ? "builtin" : ok.message()});
  return ok;
}

sdk::Status PluginRegistry::CheckDescriptor(const ChoreoPluginDescriptor* d,
                                            const std::string& file) {
  (void)file;
  if (!d) return sdk::Status::Error("its entry point returned a null descriptor");
  if (d->abi_version != CHOREO_ABI_VERSION) {
    return sdk::Status::Error("ABI version mismatch: plugin=" + std::to_string(d->abi_version) +
                              " host=" + std::to_string(CHOREO_ABI_VERSION) +
                              "; rebuild the plugin against this SDK (choreo --version)");
  }
  const uint32_t prefix = offsetof(ChoreoPluginDescriptor, factory_count) + sizeof(uint32_t);
  if (d->struct_size < prefix) {
    return sdk::Status::Error("descriptor struct size mismatch: plugin=" +
                              std::to_string(d->struct_size) + " host needs at least " +
                              std::to_string(prefix) + "; rebuild the plugin against this SDK");
  }
  const uint64_t host_tag = CHOREO_BUILD_TAG;
  if (d->build_tag != host_tag) {
    return sdk::Status::Error("build tag mismatch (" + DescribeTagDifference(d->build_tag, host_tag) +
                              "); build the plugin with the same compiler, standard library and "
                              "assert mode as the host");
  }
  if (!ValidIdPart(d->name) || !std::strchr(d->name, '.')) {
    return sdk::Status::Error(std::string("plugin name '") + (d->name ? d->name : "(null)") +
                              "' is not a dotted lowercase id such as 'choreo.spring_mesh'");
  }
  if (!d->version || !*d->version) return sdk::Status::Error("plugin version is empty");
  if (d->factory_count > 0 && !d->factories) {
    return sdk::Status::Error("factory_count is " + std::to_string(d->factory_count) +
                              " but factories is null");
  }
  for (uint32_t i = 0; i < d->factory_count; ++i) {
    const ChoreoFactory& f = d->factories[i];
    if (!ValidIdPart(f.name)) {
      return sdk::Status::Error("factory " + std::to_string(i) + " has name '" +
                                (f.name ? f.name : "(null)") +
                                "', expected lowercase letters, digits and '_'");
    }
    if (f.kind < CHOREO_KIND_SIMULATOR || f.kind > CHOREO_KIND_RENDERER) {
      return sdk::Status::Error(std::string("factory '") + f.name + "' has unknown kind " +
                                std::to_string(static_cast<int>(f.kind)));
    }
    if (!f.create || !f.destroy) {
      return sdk::Status::Error(std::string("factory '") + f.name + "' lacks create or destroy");
    }
    if (f.param_count > 0 && !f.params) {
      return sdk::Status::Error(std::string("factory '") + f.name +
                                "' declares parameters but the list is null");
    }
  }
  return sdk::Status::Ok();
}

sdk::Status PluginRegistry::Register(const ChoreoPluginDescriptor* d, const std::string& file) {
  auto known = impl_->plugin_files.find(d->name);
  if (known != impl_->plugin_files.end() && known->second != file) {
    return sdk::Status::Error(std::string("plugin '") + d->name + "' is already loaded from '" +
                              known->second + "'; remove one of the two files or fix " +
                              "CHOREO_PLUGIN_PATH");
  }
  std::vector<FactoryInfo> pending;
  for (uint32_t i = 0; i < d->factory_count; ++i) {
    FactoryInfo info{std::string(d->name) + "." + d->factories[i].name, d->name, d->version, file,
                     &d->factories[i]};
    for (const FactoryInfo& p : pending) {
      if (p.id == info.id) return sdk::Status::Error("factory id '" + info.id + "' is declared twice");
    }
    auto it = impl_->factories.find(info.id);
    if (it != impl_->factories.end() && it->second.file != file) {
      return sdk::Status::Error("factory id '" + info.id + "' is already provided by '" +
                                it->second.file + "'");
    }
    pending.push_back(std::move(info));
  }
  impl_->plugin_files[d->name] = file;
  for (FactoryInfo& info : pending) impl_->factories[info.id] = std::move(info);
  return sdk::Status::Ok();
}

sdk::Result<const FactoryInfo*> PluginRegistry::Find(const std::string& id) const {
  auto it = impl_->factories.find(id);
  if (it != impl_->factories.end()) return &it->second;
  std::vector<std::string> ids;
  for (const auto& [k, v] : impl_->factories) ids.push_back(k);
  std::string msg = "unknown plugin id '" + id + "'";
  std::string nearest = NearestName(id, ids);
  if (!nearest.empty()) msg += "; did you mean '" + nearest + "'?";
  msg += "\n  " + std::to_string(ids.size()) + " factories are loaded (list them with `choreo plugins`)";
  for (const LoadRecord& r : log_) {
    if (!r.loaded) msg += "\n  rejected: " + r.file + ": " + r.detail;
  }
  return sdk::Status::Error(msg);
}

std::vector<const FactoryInfo*> PluginRegistry::Factories() const {
  std::vector<const FactoryInfo*> out;
  for (const auto& [id, info] : impl_->factories) out.push_back(&info);
  return out;
}

}  // namespace choreo::core
