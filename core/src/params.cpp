// Parameter values of one node: defaults from the descriptor, parsing of textual values
// ("--param alpha=0.8", YAML scalars), type/range/label/length checks with messages that name
// the param, the value and what is allowed, and the saccade_value_t array handed to create.
#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>

#include "graph_check.hpp"
#include "param_detail.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

namespace saccade::host {

namespace {

using detail::num;

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string quoted(const std::string& name) { return "param '" + name + "'"; }

using detail::in_range;

// Parses a whole string as a finite double; "" on success, otherwise what is wrong.
std::string parse_double(const std::string& raw, double& out) {
  std::string t = trim(raw);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t.empty()) return "is empty, expected a number";
  const char* end = t.data() + t.size();
  auto r = std::from_chars(t.data(), end, out);
  if (r.ec == std::errc::result_out_of_range) return "is too large for a double";
  if (r.ec != std::errc() || r.ptr != end) return "is not a number";
  if (!std::isfinite(out)) return "is not a finite number";
  return "";
}

std::string parse_int(const std::string& raw, int64_t& out) {
  std::string t = trim(raw);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t.empty()) return "is empty, expected an integer";
  const char* end = t.data() + t.size();
  auto r = std::from_chars(t.data(), end, out);
  if (r.ec == std::errc::result_out_of_range) return "does not fit in a 64-bit integer";
  if (r.ec != std::errc() || r.ptr != end) return "is not an integer";
  return "";
}

}  // namespace

const char* ParamValues::type_name(int32_t type) {
  switch (type) {
    case SACCADE_PARAM_BOOL: return "bool";
    case SACCADE_PARAM_INT: return "int";
    case SACCADE_PARAM_FLOAT: return "float";
    case SACCADE_PARAM_STRING: return "string";
    case SACCADE_PARAM_ENUM: return "enum";
    case SACCADE_PARAM_PATH: return "path";
    case SACCADE_PARAM_FLOAT_LIST: return "float_list";
    default: return "unknown";
  }
}

std::string ParamValues::range_text(const saccade_param_desc_t& p) {
  // Appended piecewise: "[" + std::string trips a false -Wrestrict in GCC 12.
  std::string out;
  if (p.flags & SACCADE_PARAM_HAS_MIN) {
    out += '[';
    out += num(p.min);
  } else {
    out += "(-inf";
  }
  out += ", ";
  if (p.flags & SACCADE_PARAM_HAS_MAX) {
    out += num(p.max);
    out += ']';
  } else {
    out += "inf)";
  }
  return out;
}

std::string ParamValues::format(const saccade_param_desc_t& p, const saccade_value_t& v) {
  switch (p.type) {
    case SACCADE_PARAM_BOOL: return v.b ? "true" : "false";
    case SACCADE_PARAM_INT: return std::to_string(v.i);
    case SACCADE_PARAM_FLOAT: return num(v.f);
    case SACCADE_PARAM_STRING:
    case SACCADE_PARAM_PATH: return v.s ? v.s : "";
    case SACCADE_PARAM_ENUM:
      if (v.s) return v.s;
      if (p.enum_labels && v.i >= 0 && v.i < static_cast<int64_t>(p.enum_count) &&
          p.enum_labels[v.i])
        return p.enum_labels[v.i];
      return std::to_string(v.i);
    case SACCADE_PARAM_FLOAT_LIST: {
      std::string out = "[";
      for (uint32_t i = 0; v.list && i < v.count; ++i) out += (i ? ", " : "") + num(v.list[i]);
      return out + "]";
    }
    default: return "?";
  }
}

ParamValues::ParamValues(const saccade_node_descriptor_t& d) : d_(&d) {
  slots_.resize(d.params ? d.param_count : 0);
  for (size_t k = 0; k < slots_.size(); ++k) {
    const saccade_param_desc_t& p = *d.params[k];
    Slot& slot = slots_[k];
    slot.v.type = p.type;
    if (p.flags & SACCADE_PARAM_REQUIRED) continue;  // no default; must be set
    const saccade_value_t& def = p.default_value;
    switch (p.type) {
      case SACCADE_PARAM_BOOL: slot.v.b = def.b; break;
      case SACCADE_PARAM_INT: slot.v.i = def.i; break;
      case SACCADE_PARAM_FLOAT: slot.v.f = def.f; break;
      case SACCADE_PARAM_STRING:
      case SACCADE_PARAM_PATH: slot.s = def.s ? def.s : ""; break;
      case SACCADE_PARAM_ENUM:
        slot.v.i = def.i;
        if (p.enum_labels && def.i >= 0 && def.i < static_cast<int64_t>(p.enum_count) &&
            p.enum_labels[def.i])
          slot.s = p.enum_labels[def.i];
        break;
      case SACCADE_PARAM_FLOAT_LIST:
        if (def.list) slot.list.assign(def.list, def.list + def.count);
        break;
      default: break;
    }
  }
  fix_pointers();
}

ParamValues::ParamValues(const ParamValues& o) : d_(o.d_), slots_(o.slots_) { fix_pointers(); }

ParamValues& ParamValues::operator=(const ParamValues& o) {
  if (this != &o) {
    d_ = o.d_;
    slots_ = o.slots_;
    fix_pointers();
  }
  return *this;
}

void ParamValues::fix_pointers() {
  for (auto& slot : slots_) {
    switch (slot.v.type) {
      case SACCADE_PARAM_STRING:
      case SACCADE_PARAM_PATH:
      case SACCADE_PARAM_ENUM: slot.v.s = slot.s.c_str(); break;
      case SACCADE_PARAM_FLOAT_LIST:
        slot.v.list = slot.list.empty() ? nullptr : slot.list.data();
        slot.v.count = static_cast<uint32_t>(slot.list.size());
        break;
      default: break;
    }
  }
}

int ParamValues::index_of(const std::string& name) const {
  for (size_t k = 0; k < slots_.size(); ++k)
    if (d_->params[k]->name && name == d_->params[k]->name) return static_cast<int>(k);
  return -1;
}

std::string ParamValues::unknown_param(const std::string& name) const {
  std::string message = "unknown param '" + name + "'";
  if (slots_.empty()) return message + "; " + (d_ && d_->id ? d_->id : "this node") + " has no params";
  std::string known;
  std::vector<std::string> names;
  for (size_t k = 0; k < slots_.size(); ++k) {
    names.push_back(d_->params[k]->name);
    known += (k ? ", " : "") + names.back();
  }
  const std::string best = detail::closest(name, names);
  if (!best.empty()) return message + " (did you mean '" + best + "'?)";
  return message + "; known params: " + known;
}

const saccade_value_t* ParamValues::get(const std::string& name) const {
  int k = index_of(name);
  return k < 0 ? nullptr : &slots_[k].v;
}

bool ParamValues::is_set(const std::string& name) const {
  int k = index_of(name);
  return k >= 0 && slots_[k].set;
}

std::string ParamValues::set(const std::string& name, const std::string& text) {
  const int k = index_of(name);
  if (k < 0) return unknown_param(name);
  const saccade_param_desc_t& p = *d_->params[k];
  const std::string where = quoted(name);
  const std::string shown = "'" + text + "'";

  saccade_value_t v{};
  v.type = p.type;
  std::string label;
  std::vector<double> list;
  switch (p.type) {
    case SACCADE_PARAM_BOOL: {
      const std::string t = lower(trim(text));
      if (t == "true" || t == "1" || t == "yes" || t == "on") {
        v.b = true;
      } else if (t == "false" || t == "0" || t == "no" || t == "off") {
        v.b = false;
      } else {
        return where + ": " + shown + " is not a bool (use true/false, yes/no, on/off or 1/0)";
      }
      break;
    }
    case SACCADE_PARAM_INT:
      if (auto why = parse_int(text, v.i); !why.empty()) return where + ": " + shown + " " + why;
      break;
    case SACCADE_PARAM_FLOAT:
      if (auto why = parse_double(text, v.f); !why.empty())
        return where + ": " + shown + " " + why;
      break;
    case SACCADE_PARAM_STRING:
    case SACCADE_PARAM_PATH:
    case SACCADE_PARAM_ENUM:
      label = text;
      v.s = label.c_str();
      v.i = -1;  // ENUM: chosen by label
      break;
    case SACCADE_PARAM_FLOAT_LIST: {
      std::string t = trim(text);
      if (!t.empty() && t.front() == '[') {
        if (t.back() != ']') return where + ": " + shown + " has '[' without a closing ']'";
        t = trim(t.substr(1, t.size() - 2));
      }
      if (!t.empty()) {
        size_t start = 0, element = 0;
        for (;;) {
          size_t comma = t.find(',', start);
          const std::string part = t.substr(start, comma - start);
          double x = 0;
          ++element;
          if (auto why = parse_double(part, x); !why.empty())
            return where + ": element " + std::to_string(element) + " '" + trim(part) + "' of " +
                   shown + " " + why;
          list.push_back(x);
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
      }
      v.list = list.data();
      v.count = static_cast<uint32_t>(list.size());
      break;
    }
    default:
      return where + ": has an unknown type " + std::to_string(p.type);
  }
  return set_value(name, v);
}

std::string ParamValues::set_value(const std::string& name, const saccade_value_t& given) {
  const int k = index_of(name);
  if (k < 0) return unknown_param(name);
  const saccade_param_desc_t& p = *d_->params[k];
  const std::string where = quoted(name);
  saccade_value_t v = given;

  // Numbers convert where no information is lost (YAML "1" for a float param, "2.0" for an
  // int one).
  if (p.type == SACCADE_PARAM_FLOAT && v.type == SACCADE_PARAM_INT) {
    v.f = static_cast<double>(v.i);
    v.type = SACCADE_PARAM_FLOAT;
  } else if (p.type == SACCADE_PARAM_INT && v.type == SACCADE_PARAM_FLOAT) {
    if (!std::isfinite(v.f) || v.f != std::floor(v.f) || std::fabs(v.f) > 9.0e18)
      return where + ": " + num(v.f) + " is not an integer";
    v.i = static_cast<int64_t>(v.f);
    v.type = SACCADE_PARAM_INT;
  } else if (p.type == SACCADE_PARAM_PATH && v.type == SACCADE_PARAM_STRING) {
    v.type = SACCADE_PARAM_PATH;
  }
  if (v.type != p.type)
    return where + ": expected a value of type " + type_name(p.type) + ", got " +
           type_name(v.type);

  Slot slot;
  slot.v.type = p.type;
  slot.set = true;
  switch (p.type) {
    case SACCADE_PARAM_BOOL: slot.v.b = v.b; break;
    case SACCADE_PARAM_INT:
      if (!in_range(p, static_cast<double>(v.i)))
        return where + " = " + std::to_string(v.i) + " is out of range " + range_text(p);
      slot.v.i = v.i;
      break;
    case SACCADE_PARAM_FLOAT:
      if (!std::isfinite(v.f)) return where + " = " + num(v.f) + " is not a finite number";
      if (!in_range(p, v.f))
        return where + " = " + num(v.f) + " is out of range " + range_text(p);
      slot.v.f = v.f;
      break;
    case SACCADE_PARAM_STRING:
    case SACCADE_PARAM_PATH:
      if (v.s == nullptr) return where + ": string value is NULL";
      slot.s = v.s;
      break;
    case SACCADE_PARAM_ENUM: {
      std::string allowed;
      for (uint32_t i = 0; i < p.enum_count; ++i) allowed += (i ? ", " : "") + std::string(p.enum_labels[i]);
      if (v.s != nullptr) {
        const std::string label = v.s;
        int64_t found = -1;
        for (uint32_t i = 0; i < p.enum_count; ++i)
          if (label == p.enum_labels[i]) found = i;
        if (found < 0) {
          std::string message = where + ": '" + label + "' is not one of: " + allowed;
          std::vector<std::string> labels(p.enum_labels, p.enum_labels + p.enum_count);
          const std::string best = detail::closest(label, labels);
          if (!best.empty()) message += " (did you mean '" + best + "'?)";
          return message;
        }
        slot.v.i = found;
      } else {
        if (v.i < 0 || v.i >= static_cast<int64_t>(p.enum_count))
          return where + ": index " + std::to_string(v.i) + " is outside [0, " +
                 std::to_string(static_cast<int64_t>(p.enum_count) - 1) + "] (" + allowed + ")";
        slot.v.i = v.i;
      }
      slot.s = p.enum_labels[slot.v.i];
      break;
    }
    case SACCADE_PARAM_FLOAT_LIST: {
      if (v.count > 0 && v.list == nullptr) return where + ": list value is NULL";
      if (v.count < p.list_min_count || (p.list_max_count != 0 && v.count > p.list_max_count)) {
        std::string allowed =
            p.list_max_count == 0 ? "at least " + std::to_string(p.list_min_count)
            : p.list_min_count == p.list_max_count
                ? "exactly " + std::to_string(p.list_min_count)
                : std::to_string(p.list_min_count) + " to " + std::to_string(p.list_max_count);
        return where + " has " + std::to_string(v.count) + " element" +
               (v.count == 1 ? "" : "s") + "; allowed are " + allowed;
      }
      for (uint32_t i = 0; i < v.count; ++i) {
        if (!std::isfinite(v.list[i]))
          return where + ": element " + std::to_string(i + 1) + " = " + num(v.list[i]) +
                 " is not a finite number";
        if (!in_range(p, v.list[i]))
          return where + ": element " + std::to_string(i + 1) + " = " + num(v.list[i]) +
                 " is out of range " + range_text(p);
      }
      slot.list.assign(v.list, v.list + v.count);
      break;
    }
    default:
      return where + ": has an unknown type " + std::to_string(p.type);
  }
  slots_[k] = std::move(slot);
  fix_pointers();
  return "";
}

std::vector<std::string> ParamValues::missing_required() const {
  std::vector<std::string> out;
  for (size_t k = 0; k < slots_.size(); ++k)
    if ((d_->params[k]->flags & SACCADE_PARAM_REQUIRED) && !slots_[k].set)
      out.push_back(d_->params[k]->name);
  return out;
}

void ParamValues::resolve_paths(const std::filesystem::path& base_dir) {
  for (auto& slot : slots_) {
    if (slot.v.type != SACCADE_PARAM_PATH || !slot.set || slot.s.empty()) continue;
    std::filesystem::path p(slot.s);
    if (p.is_relative()) slot.s = (base_dir / p).lexically_normal().string();
  }
  fix_pointers();
}

std::vector<saccade_value_t> ParamValues::c_values() const {
  std::vector<saccade_value_t> out;
  out.reserve(slots_.size());
  for (const auto& slot : slots_) out.push_back(slot.v);
  return out;
}

}  // namespace saccade::host
