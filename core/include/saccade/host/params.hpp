// Parameter values: parsing from text ("--param alpha=0.8", later YAML scalars), checking
// against a descriptor (type, range, enum labels, list length), defaults, and the
// saccade_value_t array handed to create.
#pragma once

#include <saccade/saccade.h>

#include <map>
#include <string>
#include <vector>

namespace saccade::host {

// Owning storage for one node's parameter values, in descriptor order.
class ParamValues {
 public:
  explicit ParamValues(const saccade_node_descriptor_t& d);  // defaults filled in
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

  // The array for create; pointers into this object, valid while it lives unchanged.
  std::vector<saccade_value_t> c_values() const;

  // Textual form of a value as `saccade inspect` shows it ("0.8", "true", "[1, 2]", "gray").
  static std::string format(const saccade_param_desc_t& p, const saccade_value_t& v);
  static const char* type_name(int32_t type);

 private:
  struct Slot {
    saccade_value_t v{};
    std::string s;
    std::vector<double> list;
    bool set = false;
  };
  void fix_pointers();
  const saccade_node_descriptor_t* d_;
  std::vector<Slot> slots_;
};

}  // namespace saccade::host
