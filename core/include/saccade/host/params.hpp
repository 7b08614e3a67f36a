// Parameter values: parsing from text ("--param alpha=0.8", later YAML scalars), checking
// against a descriptor (type, range, enum labels, list length), defaults, and the
// saccade_value_t array handed to create.
#pragma once

#include <saccade/saccade.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace saccade::host {

// Owning storage for one node's parameter values, in descriptor order.
class ParamValues {
 public:
  explicit ParamValues(const saccade_node_descriptor_t& d);  // defaults filled in
  // No descriptor and no params (a placeholder, e.g. in a NodeSpec not yet bound to a plugin).
  ParamValues() = default;
  ParamValues(const ParamValues& o);
  ParamValues& operator=(const ParamValues& o);

  // Sets `name` from its textual form. Returns "" on success, otherwise a message naming the
  // param, the value and what is allowed, e.g.
  // "param 'alpha' = 1.5 is out of range [0, 1]" or
  // "unknown param 'alpah' (did you mean 'alpha'?)".
  std::string set(const std::string& name, const std::string& text);
  // Sets from an already-typed value (checked the same way).
  std::string set_value(const std::string& name, const saccade_value_t& v);

  // Names of REQUIRED params that have not been set.
  std::vector<std::string> missing_required() const;

  // The current value of `name` (default or set), or nullptr for an unknown name.
  const saccade_value_t* get(const std::string& name) const;
  // True if `name` was set explicitly (not left at its default).
  bool is_set(const std::string& name) const;

  // Makes every explicitly set, non-empty, relative PATH value relative to `base_dir` (the
  // directory of the config file that gave it). Defaults are left alone: they are the
  // plugin's, not relative to any config.
  void resolve_paths(const std::filesystem::path& base_dir);

  // The array for create; pointers into this object, valid while it lives unchanged.
  std::vector<saccade_value_t> c_values() const;

  // Textual form of a value as `saccade inspect` shows it ("0.8", "true", "[1, 2]", "gray").
  // set(p.name, format(p, v)) gives v back.
  static std::string format(const saccade_param_desc_t& p, const saccade_value_t& v);
  // "bool", "int", "float", "string", "enum", "path", "float_list"; "unknown" otherwise.
  static const char* type_name(int32_t type);
  // The allowed range of a number (or each list element) as text: "[0, 1]", "[0, inf)",
  // "(-inf, inf)".
  static std::string range_text(const saccade_param_desc_t& p);

 private:
  struct Slot {
    saccade_value_t v{};
    std::string s;
    std::vector<double> list;
    bool set = false;
  };
  void fix_pointers();
  // Index of `name` in the descriptor, or -1.
  int index_of(const std::string& name) const;
  // "unknown param 'x' (did you mean 'y'?)" or the list of known params.
  std::string unknown_param(const std::string& name) const;
  const saccade_node_descriptor_t* d_ = nullptr;
  std::vector<Slot> slots_;
};

}  // namespace saccade::host
