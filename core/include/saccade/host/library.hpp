// Plugin loading: dlopen of one library with ABI and descriptor checks (Library), and the
// registry of every node found on the search path (Registry).
#pragma once

#include <saccade/saccade.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::host {

// A refusal to load; what() names the file and the reason, e.g.
// "/p/libfoo.so: built for Saccade ABI 2.0; this host supports 1.x".
class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One loaded plugin library. init() has been called; the destructor calls deinit() and
// dlclose(). Shared by every NodeInfo and NodeInstance that comes from it.
class Library {
 public:
  // Loads with RTLD_NOW | RTLD_LOCAL, checks the ABI version and every descriptor.
  // Throws LoadError.
  static std::shared_ptr<Library> open(const std::filesystem::path& path);
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const saccade_entry_t& entry() const { return *entry_; }
  const saccade_node_factory_t& factory() const { return *factory_; }
  const std::vector<const saccade_node_descriptor_t*>& descriptors() const { return descs_; }

 private:
  Library() = default;
  std::filesystem::path path_;
  void* handle_ = nullptr;
  const saccade_entry_t* entry_ = nullptr;
  const saccade_node_factory_t* factory_ = nullptr;
  std::vector<const saccade_node_descriptor_t*> descs_;
  bool initialized_ = false;
};

// A node type: its descriptor and the library that provides it.
struct NodeInfo {
  const saccade_node_descriptor_t* descriptor = nullptr;
  std::shared_ptr<Library> library;
};

// Problems found in a descriptor (empty = valid): mandatory fields, id charset, SemVer, ports,
// params (finite bounds, default within range, enum labels). Each message names the field.
std::vector<std::string> check_descriptor(const saccade_node_descriptor_t& d);

class Registry {
 public:
  // Directories searched, in order: `extra` (config or command line), SACCADE_PLUGIN_PATH
  // (colon-separated), the build tree's plugin directory when the running executable is in the
  // build tree, and the install prefix's plugin directory.
  static std::vector<std::filesystem::path> default_search_path(
      const std::vector<std::filesystem::path>& extra = {});

  // Loads every lib*.so in the directories (non-recursive). Libraries that fail to load, and
  // ids already provided by another library, are recorded in problems(), not thrown.
  void scan(const std::vector<std::filesystem::path>& dirs);

  // Loads one library file and registers its nodes. Throws LoadError (including on a
  // duplicate id, naming both files).
  std::shared_ptr<Library> add_library(const std::filesystem::path& path);

  std::shared_ptr<const NodeInfo> find(const std::string& id) const;
  // Up to 3 known ids close to `id` (edit distance), best first, for "did you mean".
  std::vector<std::string> suggest(const std::string& id) const;
  // All nodes, sorted by id.
  std::vector<std::shared_ptr<const NodeInfo>> nodes() const;
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::shared_ptr<const NodeInfo>> nodes_;
  std::vector<std::string> problems_;
};

// Levenshtein distance; used for every "did you mean".
size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace saccade::host
