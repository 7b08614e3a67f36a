// Plugin loading: opens one plugin library with dlopen and checks its entry point, ABI version
// and every node descriptor (Library); gathers the nodes of every library on the search path
// and detects duplicate ids (Registry); edit distance for "did you mean" suggestions.
#include <saccade/host/library.hpp>

#include "param_detail.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <set>
#include <system_error>

// Under AddressSanitizer a library stays mapped after dlclose: otherwise memory that its
// dependencies' static constructors allocated (OpenCV's video backends, for one) is reachable
// only from unmapped globals and LeakSanitizer reports it as leaked by an "<unknown module>".
#if defined(__SANITIZE_ADDRESS__)
constexpr int kKeepMappedUnderSanitizers = RTLD_NODELETE;
#else
constexpr int kKeepMappedUnderSanitizers = 0;
#endif

namespace saccade::host {

namespace fs = std::filesystem;

namespace {

// Sizes of the structs as defined by ABI 1.0 (up to their last 1.0 field). A reader needs at
// least this much; a library built against a later minor may report more.
constexpr size_t kEntrySize1_0 =
    offsetof(saccade_entry_t, get_factory) + sizeof(saccade_entry_t::get_factory);
constexpr size_t kFactorySize1_0 =
    offsetof(saccade_node_factory_t, create) + sizeof(saccade_node_factory_t::create);
constexpr size_t kDescriptorSize1_0 = offsetof(saccade_node_descriptor_t, param_count) +
                                      sizeof(saccade_node_descriptor_t::param_count);
constexpr size_t kPortSize1_0 =
    offsetof(saccade_port_desc_t, doc) + sizeof(saccade_port_desc_t::doc);
constexpr size_t kParamSize1_0 =
    offsetof(saccade_param_desc_t, doc) + sizeof(saccade_param_desc_t::doc);
// Anything larger than this is not a struct size but garbage (an uninitialized field, a
// pointer where a size was expected).
constexpr size_t kMaxStructSize = 64 * 1024;
// Likewise for counts of nodes, ports, params, tags, labels and formats.
constexpr uint32_t kMaxCount = 10000;

constexpr uint32_t kKnownNodeFlags =
    SACCADE_NODE_DETERMINISTIC | SACCADE_NODE_SERIAL_INSTANCES | SACCADE_NODE_REALTIME |
    SACCADE_NODE_STEPPED;
constexpr uint32_t kKnownPortFlags = SACCADE_PORT_OPTIONAL;
constexpr uint32_t kKnownParamFlags = SACCADE_PARAM_REQUIRED | SACCADE_PARAM_TUNABLE |
                                      SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX;

std::string version_text(const saccade_version_t& v) {
  return std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
         std::to_string(v.patch);
}

bool empty(const char* s) { return s == nullptr || *s == '\0'; }

// Shortest text that reads back as the same double ("0.8", "1", "1e+30").
using detail::num;

std::string hex(uint32_t v) {
  char buf[16];
  auto r = std::to_chars(buf, buf + sizeof buf, v, 16);
  return "0x" + std::string(buf, r.ptr);
}

bool is_lower_identifier(const char* s) {
  if (empty(s) || !(*s >= 'a' && *s <= 'z')) return false;
  for (const char* c = s; *c; ++c) {
    if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_')) return false;
  }
  return true;
}

// Reverse-DNS id: [a-z0-9_.-], at least one dot, no empty segment.
std::string id_problem(const std::string& id) {
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
          c == '-')) {
      return "id '" + id + "' contains '" + std::string(1, c) +
             "'; allowed are a-z, 0-9, '_', '-' and '.'";
    }
  }
  if (id.find('.') == std::string::npos)
    return "id '" + id + "' needs a reverse-DNS prefix (e.g. 'org.example." + id + "')";
  if (id.front() == '.' || id.back() == '.' || id.find("..") != std::string::npos)
    return "id '" + id + "' has an empty segment (leading, trailing or double '.')";
  return "";
}

bool is_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_semver_identifier(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '-';
  });
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (;;) {
    size_t end = s.find(sep, start);
    parts.push_back(s.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return parts;
}

// SemVer 2.0.0: MAJOR.MINOR.PATCH[-PRERELEASE][+BUILD], numbers without leading zeros.
bool is_semver(const std::string& v) {
  std::string core = v, pre, build;
  if (auto plus = core.find('+'); plus != std::string::npos) {
    build = core.substr(plus + 1);
    core = core.substr(0, plus);
    for (const auto& part : split(build, '.'))
      if (!is_semver_identifier(part)) return false;
  }
  if (auto dash = core.find('-'); dash != std::string::npos) {
    pre = core.substr(dash + 1);
    core = core.substr(0, dash);
    for (const auto& part : split(pre, '.')) {
      if (!is_semver_identifier(part)) return false;
      if (is_digits(part) && part.size() > 1 && part[0] == '0') return false;
    }
  }
  auto numbers = split(core, '.');
  if (numbers.size() != 3) return false;
  for (const auto& n : numbers) {
    if (!is_digits(n) || (n.size() > 1 && n[0] == '0')) return false;
  }
  return true;
}

// A small recursive-descent reader of SPDX license expressions:
//   expr := term (("AND" | "OR") term)* ; term := "(" expr ")" | id ["+"] ["WITH" id]
// Ids are checked for their charset only; the list of known licenses is not embedded here.
class SpdxReader {
 public:
  explicit SpdxReader(const std::string& text) {
    std::string cur;
    auto flush = [&] {
      if (!cur.empty()) tokens_.push_back(cur);
      cur.clear();
    };
    for (char c : text) {
      if (c == '(' || c == ')') {
        flush();
        tokens_.emplace_back(1, c);
      } else if (c == ' ' || c == '\t') {
        flush();
      } else {
        cur += c;
      }
    }
    flush();
  }
  bool valid() {
    if (tokens_.empty()) return false;
    return expr() && pos_ == tokens_.size();
  }

 private:
  static bool is_id(const std::string& t) {
    if (t == "AND" || t == "OR" || t == "WITH" || t == "(" || t == ")") return false;
    std::string s = t;
    if (s.size() > 1 && s.back() == '+') s.pop_back();
    return std::all_of(s.begin(), s.end(), [](char c) {
      return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
             c == '-' || c == '.' || c == ':';
    });
  }
  bool at(const char* t) const { return pos_ < tokens_.size() && tokens_[pos_] == t; }
  bool expr() {
    if (!term()) return false;
    while (at("AND") || at("OR")) {
      ++pos_;
      if (!term()) return false;
    }
    return true;
  }
  bool term() {
    if (at("(")) {
      ++pos_;
      if (!expr() || !at(")")) return false;
      ++pos_;
      return true;
    }
    if (pos_ >= tokens_.size() || !is_id(tokens_[pos_])) return false;
    ++pos_;
    if (at("WITH")) {
      ++pos_;
      if (pos_ >= tokens_.size() || !is_id(tokens_[pos_])) return false;
      ++pos_;
    }
    return true;
  }
  std::vector<std::string> tokens_;
  size_t pos_ = 0;
};

std::string range_text(const saccade_param_desc_t& p) {
  bool lo = p.flags & SACCADE_PARAM_HAS_MIN, hi = p.flags & SACCADE_PARAM_HAS_MAX;
  if (lo && hi) return "[" + num(p.min) + ", " + num(p.max) + "]";
  if (lo) return "[" + num(p.min) + ", inf)";
  if (hi) return "(-inf, " + num(p.max) + "]";
  return "(-inf, inf)";
}

using detail::in_range;

const char* param_type_name(int32_t t) {
  switch (t) {
    case SACCADE_PARAM_BOOL: return "bool";
    case SACCADE_PARAM_INT: return "int";
    case SACCADE_PARAM_FLOAT: return "float";
    case SACCADE_PARAM_STRING: return "string";
    case SACCADE_PARAM_ENUM: return "enum";
    case SACCADE_PARAM_PATH: return "path";
    case SACCADE_PARAM_FLOAT_LIST: return "float_list";
    default: return nullptr;
  }
}

void check_port(const saccade_port_desc_t& port, size_t index, std::vector<std::string>& out) {
  const std::string where =
      empty(port.name) ? "port #" + std::to_string(index) : "port '" + std::string(port.name) + "'";
  if (port.struct_size < kPortSize1_0 || port.struct_size > kMaxStructSize) {
    out.push_back(where + ": struct_size " + std::to_string(port.struct_size) +
                  " is not a valid saccade_port_desc_t size (ABI 1.0 needs " +
                  std::to_string(kPortSize1_0) + ")");
    return;  // the other fields cannot be trusted
  }
  if (empty(port.name))
    out.push_back(where + ": name is empty");
  else if (!is_lower_identifier(port.name))
    out.push_back(where + ": name must match [a-z][a-z0-9_]*");
  if (port.direction != SACCADE_PORT_INPUT && port.direction != SACCADE_PORT_OUTPUT)
    out.push_back(where + ": direction " + std::to_string(port.direction) +
                  " is neither input (1) nor output (2)");
  if (empty(port.type)) out.push_back(where + ": type id is empty");
  if (port.flags & ~kKnownPortFlags)
    out.push_back(where + ": unknown flag bits " + hex(port.flags & ~kKnownPortFlags));
  if ((port.flags & SACCADE_PORT_OPTIONAL) && port.direction == SACCADE_PORT_OUTPUT)
    out.push_back(where + ": only inputs can be optional");
  if (port.format_count > kMaxCount) {
    out.push_back(where + ": format_count " + std::to_string(port.format_count) +
                  " is implausible");
  } else if (port.format_count > 0 && port.formats == nullptr) {
    out.push_back(where + ": format_count is " + std::to_string(port.format_count) +
                  " but formats is NULL");
  } else if (!empty(port.type) && std::string(port.type) == SACCADE_TYPE_IMAGE) {
    for (uint32_t i = 0; i < port.format_count; ++i) {
      int32_t f = port.formats[i];
      if (f < SACCADE_PIXEL_GRAY8 || f > SACCADE_PIXEL_DEPTH32F)
        out.push_back(where + ": formats[" + std::to_string(i) + "] = " + std::to_string(f) +
                      " is not a pixel format");
    }
  }
}

void check_param(const saccade_param_desc_t& p, size_t index, std::vector<std::string>& out) {
  const std::string where =
      empty(p.name) ? "param #" + std::to_string(index) : "param '" + std::string(p.name) + "'";
  if (p.struct_size < kParamSize1_0 || p.struct_size > kMaxStructSize) {
    out.push_back(where + ": struct_size " + std::to_string(p.struct_size) +
                  " is not a valid saccade_param_desc_t size (ABI 1.0 needs " +
                  std::to_string(kParamSize1_0) + ")");
    return;
  }
  if (empty(p.name))
    out.push_back(where + ": name is empty");
  else if (!is_lower_identifier(p.name))
    out.push_back(where + ": name must match [a-z][a-z0-9_]*");
  const char* type = param_type_name(p.type);
  if (type == nullptr) {
    out.push_back(where + ": type " + std::to_string(p.type) + " is not a param type");
    return;
  }
  if (p.flags & ~kKnownParamFlags)
    out.push_back(where + ": unknown flag bits " + hex(p.flags & ~kKnownParamFlags));
  const bool has_min = p.flags & SACCADE_PARAM_HAS_MIN, has_max = p.flags & SACCADE_PARAM_HAS_MAX;
  bool bounds_ok = true;
  if (has_min && !std::isfinite(p.min)) {
    out.push_back(where + ": min " + num(p.min) + " is not finite");
    bounds_ok = false;
  }
  if (has_max && !std::isfinite(p.max)) {
    out.push_back(where + ": max " + num(p.max) + " is not finite");
    bounds_ok = false;
  }
  if (bounds_ok && has_min && has_max && p.min > p.max) {
    out.push_back(where + ": min " + num(p.min) + " is greater than max " + num(p.max));
    bounds_ok = false;
  }
  if (!std::isfinite(p.step) || p.step < 0)
    out.push_back(where + ": step " + num(p.step) + " must be finite and >= 0");

  if (p.type == SACCADE_PARAM_ENUM) {
    if (p.enum_count == 0 || p.enum_count > kMaxCount) {
      out.push_back(where + ": an enum needs at least one label (enum_count is " +
                    std::to_string(p.enum_count) + ")");
    } else if (p.enum_labels == nullptr) {
      out.push_back(where + ": enum_count is " + std::to_string(p.enum_count) +
                    " but enum_labels is NULL");
    } else {
      std::set<std::string> seen;
      for (uint32_t i = 0; i < p.enum_count; ++i) {
        if (empty(p.enum_labels[i])) {
          out.push_back(where + ": enum label #" + std::to_string(i) + " is empty");
        } else if (!seen.insert(p.enum_labels[i]).second) {
          out.push_back(where + ": enum label '" + std::string(p.enum_labels[i]) +
                        "' appears twice");
        }
      }
    }
  }
  if (p.type == SACCADE_PARAM_FLOAT_LIST && p.list_max_count != 0 &&
      p.list_min_count > p.list_max_count) {
    out.push_back(where + ": list_min_count " + std::to_string(p.list_min_count) +
                  " is greater than list_max_count " + std::to_string(p.list_max_count));
  }

  if (p.flags & SACCADE_PARAM_REQUIRED) return;  // the default is ignored
  const saccade_value_t& v = p.default_value;
  if (v.type != p.type) {
    const char* given = param_type_name(v.type);
    out.push_back(where + ": default value has type " +
                  (given ? std::string(given) : std::to_string(v.type)) + ", expected " + type);
    return;
  }
  switch (p.type) {
    case SACCADE_PARAM_INT:
      if (bounds_ok && !in_range(p, static_cast<double>(v.i)))
        out.push_back(where + ": default " + std::to_string(v.i) + " is outside " +
                      range_text(p));
      break;
    case SACCADE_PARAM_FLOAT:
      if (!std::isfinite(v.f))
        out.push_back(where + ": default " + num(v.f) + " is not finite");
      else if (bounds_ok && !in_range(p, v.f))
        out.push_back(where + ": default " + num(v.f) + " is outside " + range_text(p));
      break;
    case SACCADE_PARAM_STRING:
    case SACCADE_PARAM_PATH:
      if (v.s == nullptr) out.push_back(where + ": default string is NULL (use \"\")");
      break;
    case SACCADE_PARAM_ENUM:
      if (p.enum_count > 0 && (v.i < 0 || v.i >= static_cast<int64_t>(p.enum_count)))
        out.push_back(where + ": default index " + std::to_string(v.i) + " is outside [0, " +
                      std::to_string(p.enum_count - 1) + "]");
      break;
    case SACCADE_PARAM_FLOAT_LIST: {
      if (v.count > 0 && v.list == nullptr) {
        out.push_back(where + ": default has " + std::to_string(v.count) +
                      " elements but list is NULL");
        break;
      }
      if (v.count < p.list_min_count || (p.list_max_count != 0 && v.count > p.list_max_count)) {
        out.push_back(where + ": default has " + std::to_string(v.count) +
                      " elements; allowed are " + std::to_string(p.list_min_count) + " to " +
                      (p.list_max_count ? std::to_string(p.list_max_count) : "any number"));
      }
      for (uint32_t i = 0; i < v.count && v.count <= kMaxCount; ++i) {
        if (!std::isfinite(v.list[i]))
          out.push_back(where + ": default element " + std::to_string(i) + " (" +
                        num(v.list[i]) + ") is not finite");
        else if (bounds_ok && !in_range(p, v.list[i]))
          out.push_back(where + ": default element " + std::to_string(i) + " (" +
                        num(v.list[i]) + ") is outside " + range_text(p));
      }
      break;
    }
    default:
      break;
  }
}

}  // namespace

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t substitution = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitution});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> check_descriptor(const saccade_node_descriptor_t& d) {
  std::vector<std::string> out;
  if (d.struct_size < kDescriptorSize1_0 || d.struct_size > kMaxStructSize) {
    out.push_back("struct_size " + std::to_string(d.struct_size) +
                  " is not a valid saccade_node_descriptor_t size (ABI 1.0 needs " +
                  std::to_string(kDescriptorSize1_0) + ")");
    return out;  // nothing else can be read safely
  }
  if (empty(d.id)) {
    out.push_back("id is empty");
  } else if (auto problem = id_problem(d.id); !problem.empty()) {
    out.push_back(problem);
  }
  if (empty(d.name)) out.push_back("name is empty");
  if (empty(d.version))
    out.push_back("version is empty");
  else if (!is_semver(d.version))
    out.push_back("version '" + std::string(d.version) +
                  "' is not SemVer 2.0 (MAJOR.MINOR.PATCH, e.g. '1.0.0')");
  if (empty(d.summary)) out.push_back("summary is empty");
  if (empty(d.vendor)) out.push_back("vendor is empty");
  if (empty(d.license))
    out.push_back("license is empty");
  else if (!SpdxReader(d.license).valid())
    out.push_back("license '" + std::string(d.license) +
                  "' is not an SPDX expression (e.g. 'Apache-2.0', 'MIT OR BSD-3-Clause')");
  if (d.kind != SACCADE_KIND_SOURCE && d.kind != SACCADE_KIND_FILTER && d.kind != SACCADE_KIND_SINK)
    out.push_back("kind " + std::to_string(d.kind) +
                  " is not source (1), filter (2) or sink (3)");
  if (d.flags & ~kKnownNodeFlags)
    out.push_back("flags: unknown bits " + hex(d.flags & ~kKnownNodeFlags));

  if (d.tag_count > kMaxCount) {
    out.push_back("tag_count " + std::to_string(d.tag_count) + " is implausible");
  } else if (d.tag_count > 0 && d.tags == nullptr) {
    out.push_back("tag_count is " + std::to_string(d.tag_count) + " but tags is NULL");
  } else {
    for (uint32_t i = 0; i < d.tag_count; ++i)
      if (empty(d.tags[i])) out.push_back("tag #" + std::to_string(i) + " is empty");
  }

  size_t inputs = 0, outputs = 0;
  if (d.port_count > kMaxCount) {
    out.push_back("port_count " + std::to_string(d.port_count) + " is implausible");
  } else if (d.port_count > 0 && d.ports == nullptr) {
    out.push_back("port_count is " + std::to_string(d.port_count) + " but ports is NULL");
  } else {
    std::set<std::string> names;
    for (uint32_t i = 0; i < d.port_count; ++i) {
      const saccade_port_desc_t* port = d.ports[i];
      if (port == nullptr) {
        out.push_back("port #" + std::to_string(i) + " is NULL");
        continue;
      }
      check_port(*port, i, out);
      if (port->struct_size < kPortSize1_0 || port->struct_size > kMaxStructSize) continue;
      if (!empty(port->name) && !names.insert(port->name).second)
        out.push_back("port '" + std::string(port->name) + "' is declared twice");
      if (port->direction == SACCADE_PORT_INPUT) ++inputs;
      if (port->direction == SACCADE_PORT_OUTPUT) ++outputs;
    }
  }
  if (d.kind == SACCADE_KIND_SOURCE && inputs > 0)
    out.push_back("kind is source but the node declares " + std::to_string(inputs) + " input(s)");
  if (d.kind == SACCADE_KIND_SINK && outputs > 0)
    out.push_back("kind is sink but the node declares " + std::to_string(outputs) + " output(s)");
  if ((d.kind == SACCADE_KIND_SOURCE || d.kind == SACCADE_KIND_FILTER) && outputs == 0)
    out.push_back(std::string("kind is ") + (d.kind == SACCADE_KIND_SOURCE ? "source" : "filter") +
                  " but the node declares no output");
  if ((d.kind == SACCADE_KIND_SINK || d.kind == SACCADE_KIND_FILTER) && inputs == 0)
    out.push_back(std::string("kind is ") + (d.kind == SACCADE_KIND_SINK ? "sink" : "filter") +
                  " but the node declares no input");

  if (d.param_count > kMaxCount) {
    out.push_back("param_count " + std::to_string(d.param_count) + " is implausible");
  } else if (d.param_count > 0 && d.params == nullptr) {
    out.push_back("param_count is " + std::to_string(d.param_count) + " but params is NULL");
  } else {
    std::set<std::string> names;
    for (uint32_t i = 0; i < d.param_count; ++i) {
      const saccade_param_desc_t* p = d.params[i];
      if (p == nullptr) {
        out.push_back("param #" + std::to_string(i) + " is NULL");
        continue;
      }
      check_param(*p, i, out);
      if (p->struct_size < kParamSize1_0 || p->struct_size > kMaxStructSize) continue;
      if (!empty(p->name) && !names.insert(p->name).second)
        out.push_back("param '" + std::string(p->name) + "' is declared twice");
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Library

std::shared_ptr<Library> Library::open(const fs::path& path) {
  const std::string where = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw LoadError(where + ": no such file");
  if (fs::is_directory(path, ec)) throw LoadError(where + ": is a directory, not a library");

  // The object exists from here on, so every early exit below runs deinit/dlclose as needed.
  std::shared_ptr<Library> lib(new Library());
  lib->path_ = path;

  dlerror();
  // An absolute path: a bare "libfoo.so" would make dlopen search the system library path
  // instead of the current directory.
  lib->handle_ = dlopen(fs::absolute(path).c_str(), RTLD_NOW | RTLD_LOCAL | kKeepMappedUnderSanitizers);
  if (lib->handle_ == nullptr) {
    const char* why = dlerror();
    throw LoadError(where + ": cannot be loaded: " + (why ? why : "unknown dlopen error"));
  }
  dlerror();
  void* symbol = dlsym(lib->handle_, SACCADE_ENTRY_SYMBOL);
  if (symbol == nullptr)
    throw LoadError(where + ": not a Saccade plugin (no '" SACCADE_ENTRY_SYMBOL "' symbol)");
  const auto* entry = static_cast<const saccade_entry_t*>(symbol);
  if (entry->struct_size < kEntrySize1_0 || entry->struct_size > kMaxStructSize)
    throw LoadError(where + ": saccade_entry.struct_size is " +
                    std::to_string(entry->struct_size) + ", not a valid saccade_entry_t size" +
                    " (ABI 1.0 needs at least " + std::to_string(kEntrySize1_0) + ")");

  const saccade_version_t& abi = entry->abi_version;
  if (abi.major != SACCADE_ABI_MAJOR)
    throw LoadError(where + ": built for Saccade ABI " + std::to_string(abi.major) + "." +
                    std::to_string(abi.minor) + "; this host supports " +
                    std::to_string(SACCADE_ABI_MAJOR) + ".x");
  // A newer minor is refused: such a library may rely on host services or struct fields this
  // host does not provide, and the ABI promises only that a host accepts minors up to its own.
  if (abi.minor > SACCADE_ABI_MINOR)
    throw LoadError(where + ": built for Saccade ABI " + version_text(abi) +
                    ", newer than this host's " + std::to_string(SACCADE_ABI_MAJOR) + "." +
                    std::to_string(SACCADE_ABI_MINOR) + "; update the host or rebuild the plugin");
  if (entry->init == nullptr || entry->deinit == nullptr || entry->get_factory == nullptr)
    throw LoadError(where + ": saccade_entry has a NULL init, deinit or get_factory");
  if (empty(entry->library_name)) throw LoadError(where + ": saccade_entry.library_name is empty");
  if (empty(entry->library_version))
    throw LoadError(where + ": saccade_entry.library_version is empty");
  lib->entry_ = entry;

  if (!entry->init(where.c_str()))
    throw LoadError(where + ": the library's init() failed");
  lib->initialized_ = true;

  const auto* factory =
      static_cast<const saccade_node_factory_t*>(entry->get_factory(SACCADE_NODE_FACTORY_ID));
  if (factory == nullptr)
    throw LoadError(where + ": get_factory(\"" SACCADE_NODE_FACTORY_ID "\") returned NULL");
  if (factory->struct_size < kFactorySize1_0 || factory->struct_size > kMaxStructSize)
    throw LoadError(where + ": node factory struct_size " + std::to_string(factory->struct_size) +
                    " is not a valid saccade_node_factory_t size");
  if (factory->count == nullptr || factory->descriptor == nullptr || factory->create == nullptr)
    throw LoadError(where + ": the node factory has a NULL count, descriptor or create");
  lib->factory_ = factory;

  const uint32_t count = factory->count(factory);
  if (count == 0) throw LoadError(where + ": the node factory lists no nodes");
  if (count > kMaxCount)
    throw LoadError(where + ": the node factory claims " + std::to_string(count) + " nodes");

  std::vector<std::string> problems;
  std::set<std::string> ids;
  for (uint32_t i = 0; i < count; ++i) {
    const saccade_node_descriptor_t* d = factory->descriptor(factory, i);
    if (d == nullptr) {
      problems.push_back("node #" + std::to_string(i) + ": descriptor() returned NULL");
      continue;
    }
    const bool has_id =
        d->struct_size >= kDescriptorSize1_0 && d->struct_size <= kMaxStructSize && !empty(d->id);
    const std::string node =
        has_id ? "node '" + std::string(d->id) + "'" : "node #" + std::to_string(i);
    for (const auto& problem : check_descriptor(*d)) problems.push_back(node + ": " + problem);
    if (has_id && !ids.insert(d->id).second)
      problems.push_back(node + ": id is used by two nodes of this library");
    lib->descs_.push_back(d);
  }
  if (!problems.empty()) {
    std::string message = where + ": invalid node descriptor" + (problems.size() > 1 ? "s" : "");
    for (const auto& problem : problems) message += "\n  " + problem;
    throw LoadError(message);
  }
  return lib;
}

Library::~Library() {
  if (initialized_ && entry_ != nullptr) entry_->deinit();
  if (handle_ != nullptr) dlclose(handle_);
}

// ---------------------------------------------------------------------------------------------
// Registry

namespace {

fs::path canonical_or_self(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

bool is_inside(const fs::path& file, const fs::path& dir) {
  auto f = file.begin(), d = dir.begin();
  for (; d != dir.end(); ++d, ++f) {
    if (d->empty()) continue;  // trailing separator
    if (f == file.end() || *f != *d) return false;
  }
  return true;
}

}  // namespace

std::vector<fs::path> Registry::default_search_path(const std::vector<fs::path>& extra) {
  std::vector<fs::path> dirs = extra;
  if (const char* env = std::getenv("SACCADE_PLUGIN_PATH"); env != nullptr) {
    for (const auto& part : split(env, ':'))
      if (!part.empty()) dirs.emplace_back(part);
  }
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
#if defined(SACCADE_BUILD_DIR) && defined(SACCADE_BUILD_PLUGIN_DIR)
    if (is_inside(exe, canonical_or_self(SACCADE_BUILD_DIR))) dirs.emplace_back(SACCADE_BUILD_PLUGIN_DIR);
#endif
#if defined(SACCADE_INSTALL_PLUGIN_DIR)
    // <prefix>/bin/saccade -> <prefix>/<libdir>/saccade/plugins
    fs::path installed = exe.parent_path().parent_path() / SACCADE_INSTALL_PLUGIN_DIR;
    if (fs::is_directory(installed, ec)) dirs.push_back(installed);
#endif
  }
  // The same directory listed twice is searched once, at its first position.
  std::vector<fs::path> unique;
  std::set<fs::path> seen;
  for (const auto& dir : dirs)
    if (seen.insert(canonical_or_self(dir)).second) unique.push_back(dir);
  return unique;
}

void Registry::scan(const std::vector<fs::path>& dirs) {
  std::set<fs::path> tried;  // a file reached through two directories is loaded once
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;  // search path entries may not exist
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("lib", 0) == 0 && name.size() > 6 &&
          name.compare(name.size() - 3, 3, ".so") == 0 && !entry.is_directory(ec))
        files.push_back(entry.path());
    }
    if (ec) problems_.push_back(dir.string() + ": cannot be listed: " + ec.message());
    // Sorted so that "the first library wins" does not depend on directory order.
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      const fs::path canonical = canonical_or_self(file);
      if (!tried.insert(canonical).second) continue;
      bool loaded = std::any_of(nodes_.begin(), nodes_.end(), [&](const auto& n) {
        return canonical_or_self(n->library->path()) == canonical;
      });
      if (loaded) continue;
      std::shared_ptr<Library> lib;
      try {
        lib = Library::open(file);
      } catch (const LoadError& e) {
        problems_.push_back(e.what());
        continue;
      }
      for (const auto* d : lib->descriptors()) {
        if (auto existing = find(d->id)) {
          problems_.push_back(file.string() + ": node '" + d->id + "' is already provided by " +
                              existing->library->path().string() + "; ignoring this one");
          continue;
        }
        nodes_.push_back(std::make_shared<const NodeInfo>(NodeInfo{d, lib}));
      }
    }
  }
  std::sort(nodes_.begin(), nodes_.end(), [](const auto& a, const auto& b) {
    return std::string(a->descriptor->id) < b->descriptor->id;
  });
}

std::shared_ptr<Library> Registry::add_library(const fs::path& path) {
  const fs::path canonical = canonical_or_self(path);
  for (const auto& n : nodes_)
    if (canonical_or_self(n->library->path()) == canonical) return n->library;
  std::shared_ptr<Library> lib = Library::open(path);
  for (const auto* d : lib->descriptors()) {
    if (auto existing = find(d->id))
      throw LoadError(path.string() + ": node '" + d->id + "' is already provided by " +
                      existing->library->path().string());
  }
  for (const auto* d : lib->descriptors())
    nodes_.push_back(std::make_shared<const NodeInfo>(NodeInfo{d, lib}));
  std::sort(nodes_.begin(), nodes_.end(), [](const auto& a, const auto& b) {
    return std::string(a->descriptor->id) < b->descriptor->id;
  });
  return lib;
}

std::shared_ptr<const NodeInfo> Registry::find(const std::string& id) const {
  for (const auto& n : nodes_)
    if (id == n->descriptor->id) return n;
  return nullptr;
}

std::vector<std::string> Registry::suggest(const std::string& id) const {
  // Score: an id whose last segment(s) equal the query ("temporal_blend") ranks first, then
  // ids within a small edit distance.
  std::vector<std::pair<size_t, std::string>> scored;
  const size_t limit = std::max<size_t>(2, id.size() / 3);
  for (const auto& n : nodes_) {
    const std::string candidate = n->descriptor->id;
    if (candidate.size() > id.size() && !id.empty() &&
        candidate.compare(candidate.size() - id.size(), id.size(), id) == 0 &&
        candidate[candidate.size() - id.size() - 1] == '.') {
      scored.emplace_back(0, candidate);
      continue;
    }
    size_t d = edit_distance(id, candidate);
    if (d <= limit) scored.emplace_back(d, candidate);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (size_t i = 0; i < scored.size() && i < 3; ++i) out.push_back(scored[i].second);
  return out;
}

std::vector<std::shared_ptr<const NodeInfo>> Registry::nodes() const { return nodes_; }

}  // namespace saccade::host
