// Conformance checks of a library as a whole (loading, exported symbols, ABI version,
// init/deinit) and of its static data (descriptors, parameter validation by the host).
#include "internal.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>

namespace saccade::conformance::detail {

namespace {

std::string num(double v) {
  char b[40];
  snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// ---- library.loads ------------------------------------------------------------------------

Verdict library_loads(Context& ctx) {
  auto* raw = ctx.raw();
  if (!raw) return fail(ctx.raw_error());
  const auto& e = raw->entry();
  std::string what = "dlopen(RTLD_NOW) and init succeeded; " +
                     std::to_string(raw->descriptors().size()) + " node(s)";
  if (e.abi_version.major != SACCADE_ABI_MAJOR)
    return pass(what + "; the host refuses its ABI version (see library.abi_version)");
  try {
    host::Library::open(ctx.library_path);
  } catch (const std::exception& ex) {
    return fail(std::string("the host refuses the library: ") + ex.what());
  }
  return pass(what + "; the host loads it");
}

// ---- library.exports ----------------------------------------------------------------------

bool linker_symbol(const std::string& n) {
  static const std::set<std::string> names = {"_init", "_fini", "__bss_start", "_edata",
                                              "_end", "__end__", "_etext", "__data_start",
                                              "data_start", "__dso_handle"};
  // AddressSanitizer's instrumentation exports ODR indicators of global variables.
  return names.count(n) > 0 || n.rfind("__odr_asan", 0) == 0 || n.rfind("__asan_", 0) == 0;
}

template <class Ehdr, class Shdr, class Sym>
std::string read_exports(const uint8_t* base, size_t size, std::vector<std::string>& out) {
  if (size < sizeof(Ehdr)) return "file too small for an ELF header";
  const auto* eh = reinterpret_cast<const Ehdr*>(base);
  if (eh->e_shoff == 0 || eh->e_shentsize != sizeof(Shdr) ||
      eh->e_shoff + uint64_t(eh->e_shnum) * sizeof(Shdr) > size)
    return "malformed section header table";
  const auto* sh = reinterpret_cast<const Shdr*>(base + eh->e_shoff);
  bool found = false;
  for (unsigned i = 0; i < eh->e_shnum; ++i) {
    if (sh[i].sh_type != SHT_DYNSYM) continue;
    found = true;
    if (sh[i].sh_link >= eh->e_shnum) return "dynsym has a bad string table link";
    const Shdr& strtab = sh[sh[i].sh_link];
    if (sh[i].sh_offset + sh[i].sh_size > size || strtab.sh_offset + strtab.sh_size > size ||
        sh[i].sh_entsize != sizeof(Sym))
      return "malformed .dynsym";
    const auto* syms = reinterpret_cast<const Sym*>(base + sh[i].sh_offset);
    size_t count = sh[i].sh_size / sizeof(Sym);
    const char* strs = reinterpret_cast<const char*>(base + strtab.sh_offset);
    for (size_t k = 1; k < count; ++k) {
      const Sym& s = syms[k];
      if (s.st_shndx == SHN_UNDEF) continue;
      unsigned bind = s.st_info >> 4, type = s.st_info & 0xf;
      if (bind != STB_GLOBAL && bind != STB_WEAK && bind != STB_GNU_UNIQUE) continue;
      if (type == STT_SECTION || type == STT_FILE) continue;
      // Version-node names (e.g. "SACCADE_1") are absolute symbols of value 0.
      if (s.st_shndx == SHN_ABS && s.st_value == 0) continue;
      if (s.st_name >= strtab.sh_size) return "symbol name out of bounds";
      std::string name(strs + s.st_name, strnlen(strs + s.st_name, strtab.sh_size - s.st_name));
      if (name == SACCADE_ENTRY_SYMBOL || linker_symbol(name)) continue;
      out.push_back(name);
    }
  }
  if (!found) return "no .dynsym section";
  return "";
}

Verdict library_exports(Context& ctx) {
  int fd = ::open(ctx.library_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(ctx.library_path + ": cannot open: " + strerror(errno));
  struct stat st {};
  fstat(fd, &st);
  size_t size = size_t(st.st_size);
  void* map = size ? mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0) : MAP_FAILED;
  ::close(fd);
  if (map == MAP_FAILED) return fail(ctx.library_path + ": cannot map the file");
  const auto* b = static_cast<const uint8_t*>(map);
  std::vector<std::string> extra;
  std::string err;
  if (size < EI_NIDENT || memcmp(b, ELFMAG, SELFMAG) != 0)
    err = "not an ELF file";
  else if (b[EI_CLASS] == ELFCLASS64)
    err = read_exports<Elf64_Ehdr, Elf64_Shdr, Elf64_Sym>(b, size, extra);
  else
    err = read_exports<Elf32_Ehdr, Elf32_Shdr, Elf32_Sym>(b, size, extra);
  munmap(map, size);
  if (!err.empty()) return fail(ctx.library_path + ": " + err);
  if (extra.empty()) return pass("only '" SACCADE_ENTRY_SYMBOL "' is exported");
  std::string list;
  for (size_t i = 0; i < extra.size() && i < 10; ++i) list += (i ? ", " : "") + extra[i];
  if (extra.size() > 10) list += ", ...";
  return fail("exports " + std::to_string(extra.size()) + " symbol(s) besides '" SACCADE_ENTRY_SYMBOL
              "': " + list +
              "; build with saccade_add_plugin() (hidden visibility and the version script)");
}

// ---- library.abi_version ------------------------------------------------------------------

Verdict library_abi_version(Context& ctx) {
  auto* raw = ctx.raw();
  if (!raw) return skip("the library does not load: " + ctx.raw_error());
  const auto& v = raw->entry().abi_version;
  std::string built = std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
                      std::to_string(v.patch);
  std::string host_message;
  bool host_refuses = false;
  try {
    host::Library::open(ctx.library_path);
  } catch (const std::exception& e) {
    host_refuses = true;
    host_message = e.what();
  }
  if (v.major != SACCADE_ABI_MAJOR || v.minor > SACCADE_ABI_MINOR) {
    std::string m = "built for Saccade ABI " + built + "; this host supports " +
                    std::to_string(SACCADE_ABI_MAJOR) + ".x up to " +
                    std::to_string(SACCADE_ABI_MAJOR) + "." + std::to_string(SACCADE_ABI_MINOR);
    if (!host_refuses) return fail(m + ", but the host loaded it anyway");
    return fail(m + "; the host says: " + host_message);
  }
  return pass("ABI " + built);
}

// ---- library.init_twice -------------------------------------------------------------------

Verdict library_init_twice(Context& ctx) {
  void* h = dlopen(ctx.library_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) return skip("the library does not load (see library.loads)");
  auto* e = static_cast<const saccade_entry_t*>(dlsym(h, SACCADE_ENTRY_SYMBOL));
  if (!e || !e->init || !e->deinit || !e->get_factory) {
    dlclose(h);
    return skip("no usable entry (see library.loads)");
  }
  auto count_nodes = [&]() -> long {
    auto* f = static_cast<const saccade_node_factory_t*>(e->get_factory(SACCADE_NODE_FACTORY_ID));
    if (!f || !f->count) return -1;
    return long(f->count(f));
  };
  std::vector<std::string> problems;
  if (!e->init(ctx.library_path.c_str())) {
    dlclose(h);
    return skip("init returned false (see library.loads)");
  }
  long first = count_nodes();
  if (!e->init(ctx.library_path.c_str())) problems.push_back("a second init returned false");
  else {
    if (count_nodes() != first) problems.push_back("the node count changed after a second init");
    e->deinit();
    // One reference remains: the factory must still work.
    if (count_nodes() != first)
      problems.push_back("after init, init, deinit the factory no longer lists the same nodes");
  }
  e->deinit();
  // Fully deinitialized, then initialized again (a scan followed by a load).
  if (!e->init(ctx.library_path.c_str()))
    problems.push_back("init after a complete deinit returned false");
  else {
    if (count_nodes() != first)
      problems.push_back("the node count differs after re-initialization");
    e->deinit();
  }
  dlclose(h);
  if (!problems.empty()) return fail(join(problems));
  return pass("init, init, deinit, deinit, init, deinit");
}

// ---- descriptor.unique_ids ----------------------------------------------------------------

Verdict descriptor_unique_ids(Context& ctx) {
  auto* raw = ctx.raw();
  if (!raw) return skip("the library does not load: " + ctx.raw_error());
  std::map<std::string, std::vector<size_t>> seen;
  for (size_t i = 0; i < raw->descriptors().size(); ++i) {
    const auto* d = raw->descriptors()[i];
    if (d->id) seen[d->id].push_back(i);
  }
  std::vector<std::string> dup;
  for (const auto& [id, idx] : seen)
    if (idx.size() > 1) {
      std::string where;
      for (size_t k = 0; k < idx.size(); ++k) where += (k ? ", " : "") + std::to_string(idx[k]);
      dup.push_back("id '" + id + "' is declared by nodes " + where);
    }
  if (!dup.empty()) return fail(join(dup) + " (ids must be unique; they are permanent)");
  return pass(std::to_string(seen.size()) + " distinct id(s)");
}

// ---- descriptor.fields / descriptor.params ------------------------------------------------

const saccade_node_descriptor_t* need_descriptor(Context& ctx) {
  const auto* d = ctx.raw_descriptor();
  if (!d) throw CheckSkip("the library does not load: " + ctx.raw_error());
  return d;
}

std::vector<std::string> checked(const saccade_node_descriptor_t& d) {
  try {
    return host::check_descriptor(d);
  } catch (const std::exception& e) {
    return {std::string("check_descriptor threw: ") + e.what()};
  }
}

// Problems check_descriptor finds that are not about params.
std::vector<std::string> field_problems(const saccade_node_descriptor_t& d) {
  saccade_node_descriptor_t no_params = d;
  no_params.params = nullptr;
  no_params.param_count = 0;
  return checked(no_params);
}

Verdict descriptor_fields(Context& ctx) {
  const auto* d = need_descriptor(ctx);
  if (d->struct_size < offsetof(saccade_node_descriptor_t, param_count) + sizeof(d->param_count))
    return fail("descriptor struct_size = " + std::to_string(d->struct_size) +
                " is smaller than the v1 descriptor");
  auto p = field_problems(*d);
  if (!p.empty()) return fail(join(p));
  return pass("id, name, SemVer, summary, vendor, license, kind and ports are valid");
}

// Independent rules, so that a hole in check_descriptor cannot hide a bad default.
std::vector<std::string> own_param_rules(const saccade_node_descriptor_t& d) {
  std::vector<std::string> out;
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const auto* p = d.params ? d.params[i] : nullptr;
    if (!p) {
      out.push_back("param " + std::to_string(i) + " is NULL");
      continue;
    }
    std::string n = p->name ? p->name : "#" + std::to_string(i);
    bool has_min = p->flags & SACCADE_PARAM_HAS_MIN, has_max = p->flags & SACCADE_PARAM_HAS_MAX;
    if (has_min && !std::isfinite(p->min)) out.push_back("param '" + n + "': min is not finite");
    if (has_max && !std::isfinite(p->max)) out.push_back("param '" + n + "': max is not finite");
    if (has_min && has_max && p->min > p->max)
      out.push_back("param '" + n + "': min " + num(p->min) + " > max " + num(p->max));
    if (p->flags & SACCADE_PARAM_REQUIRED) continue;
    const auto& v = p->default_value;
    auto range = [&](double x) {
      if ((has_min && x < p->min) || (has_max && x > p->max))
        out.push_back("param '" + n + "': default " + num(x) + " is outside [" +
                      (has_min ? num(p->min) : "-inf") + ", " + (has_max ? num(p->max) : "inf") +
                      "]");
    };
    switch (p->type) {
      case SACCADE_PARAM_INT: range(double(v.i)); break;
      case SACCADE_PARAM_FLOAT:
        if (!std::isfinite(v.f)) out.push_back("param '" + n + "': default is not finite");
        else range(v.f);
        break;
      case SACCADE_PARAM_ENUM:
        if (p->enum_count == 0 || !p->enum_labels)
          out.push_back("param '" + n + "': enum without labels");
        else if (v.i < 0 || uint64_t(v.i) >= p->enum_count)
          out.push_back("param '" + n + "': default index " + std::to_string(v.i) +
                        " is not one of its " + std::to_string(p->enum_count) + " labels");
        break;
      case SACCADE_PARAM_FLOAT_LIST:
        if (v.count && !v.list) out.push_back("param '" + n + "': default list is NULL");
        else
          for (uint32_t k = 0; k < v.count; ++k) range(v.list[k]);
        break;
      default: break;
    }
  }
  return out;
}

Verdict descriptor_params(Context& ctx) {
  const auto* d = need_descriptor(ctx);
  auto all = checked(*d);
  auto fields = field_problems(*d);
  std::multiset<std::string> f(fields.begin(), fields.end());
  std::vector<std::string> params;
  for (const auto& m : all) {
    auto it = f.find(m);
    if (it != f.end()) f.erase(it);
    else params.push_back(m);
  }
  if (params.empty()) params = own_param_rules(*d);
  if (!params.empty()) return fail(join(params));
  return pass(std::to_string(d->param_count) + " param(s) valid");
}

// ---- params.* -----------------------------------------------------------------------------

const saccade_node_descriptor_t* host_descriptor(Context& ctx) {
  auto info = ctx.node_info();
  if (!info) throw CheckSkip("the host does not load the library (see library.loads)");
  return info->descriptor;
}

struct Refusals {
  std::vector<std::string> problems;
  std::vector<std::string> warnings;
  int tried = 0;
  // `message` is what ParamValues returned for a value it must refuse.
  void expect_refused(const std::string& param, const std::string& what,
                      const std::string& message) {
    ++tried;
    if (message.empty())
      problems.push_back("param '" + param + "': " + what + " was accepted");
    else if (message.find(param) == std::string::npos)
      warnings.push_back("param '" + param + "': the refusal of " + what +
                         " does not name the param: \"" + message + "\"");
  }
  Verdict verdict(const std::string& ok) const {
    if (!problems.empty()) return fail(join(problems));
    if (!warnings.empty()) return warn(join(warnings));
    if (tried == 0) return skip(ok.empty() ? "nothing to try" : ok);
    return pass(std::to_string(tried) + " bad value(s) refused with a message" +
                (ok.empty() ? "" : "; " + ok));
  }
};

saccade_value_t typed(int32_t type) {
  saccade_value_t v{};
  v.type = type;
  return v;
}

// Creates an instance with `pv`; returns a problem, or "" if create succeeded or failed with
// a message.
std::string try_create(Context& ctx, const host::ParamValues& pv, const std::string& what) {
  try {
    auto inst = make_instance(ctx, std::make_shared<host::PacketFactory>(), &pv, false);
  } catch (const CheckSkip&) {
    // create refused the value with a message: acceptable.
  } catch (const CheckFailure& e) {
    return what + ": " + e.what();
  }
  return "";
}

Verdict params_out_of_range(Context& ctx) {
  const auto* d = host_descriptor(ctx);
  Refusals r;
  std::vector<std::string> create_problems;
  int creates = 0;
  for (uint32_t i = 0; i < d->param_count; ++i) {
    const auto* p = d->params[i];
    std::string n = p->name;
    bool has_min = p->flags & SACCADE_PARAM_HAS_MIN, has_max = p->flags & SACCADE_PARAM_HAS_MAX;
    std::vector<std::pair<std::string, std::string>> boundaries;  // text, description
    if (p->type == SACCADE_PARAM_INT) {
      if (has_min && p->min > -9.2e18) {
        host::ParamValues pv(*d);
        std::string t = std::to_string(int64_t(std::ceil(p->min)) - 1);
        r.expect_refused(n, "value " + t + " below min " + num(p->min), pv.set(n, t));
        boundaries.push_back({std::to_string(int64_t(std::ceil(p->min))), "min"});
      }
      if (has_max && p->max < 9.2e18) {
        host::ParamValues pv(*d);
        std::string t = std::to_string(int64_t(std::floor(p->max)) + 1);
        r.expect_refused(n, "value " + t + " above max " + num(p->max), pv.set(n, t));
        boundaries.push_back({std::to_string(int64_t(std::floor(p->max))), "max"});
      }
    } else if (p->type == SACCADE_PARAM_FLOAT) {
      if (has_min) {
        host::ParamValues pv(*d);
        std::string t = num(p->min - std::max(1.0, std::fabs(p->min) * 0.5));
        r.expect_refused(n, "value " + t + " below min " + num(p->min), pv.set(n, t));
        boundaries.push_back({num(p->min), "min"});
      }
      if (has_max) {
        host::ParamValues pv(*d);
        std::string t = num(p->max + std::max(1.0, std::fabs(p->max) * 0.5));
        r.expect_refused(n, "value " + t + " above max " + num(p->max), pv.set(n, t));
        boundaries.push_back({num(p->max), "max"});
      }
      host::ParamValues pv(*d);
      r.expect_refused(n, "NaN", pv.set(n, "nan"));
    } else if (p->type == SACCADE_PARAM_ENUM) {
      host::ParamValues pv(*d);
      r.expect_refused(n, "the label 'zz_not_a_label'", pv.set(n, "zz_not_a_label"));
      for (uint32_t k = 0; k < p->enum_count; ++k)
        if (p->enum_labels[k]) boundaries.push_back({p->enum_labels[k], "label"});
    } else if (p->type == SACCADE_PARAM_BOOL) {
      boundaries.push_back({"true", "true"});
      boundaries.push_back({"false", "false"});
    } else if (p->type == SACCADE_PARAM_FLOAT_LIST) {
      uint32_t len = std::max<uint32_t>(p->list_min_count, 1);
      if (p->list_max_count && len > p->list_max_count) len = p->list_max_count;
      double inside = has_min ? p->min : has_max ? p->max : 0.0;
      if (has_min) {
        std::vector<double> l(len, inside);
        l[0] = p->min - std::max(1.0, std::fabs(p->min) * 0.5);
        auto v = typed(SACCADE_PARAM_FLOAT_LIST);
        v.list = l.data();
        v.count = len;
        host::ParamValues pv(*d);
        r.expect_refused(n, "a list element below min " + num(p->min), pv.set_value(n, v));
      }
      if (has_max) {
        std::vector<double> l(len, inside);
        l[0] = p->max + std::max(1.0, std::fabs(p->max) * 0.5);
        auto v = typed(SACCADE_PARAM_FLOAT_LIST);
        v.list = l.data();
        v.count = len;
        host::ParamValues pv(*d);
        r.expect_refused(n, "a list element above max " + num(p->max), pv.set_value(n, v));
      }
      if (p->list_min_count > 0) {
        std::vector<double> l(p->list_min_count, inside);
        auto v = typed(SACCADE_PARAM_FLOAT_LIST);
        v.list = l.data();
        v.count = p->list_min_count - 1;
        host::ParamValues pv(*d);
        r.expect_refused(n, "a list of " + std::to_string(v.count) + " elements (minimum " +
                                std::to_string(p->list_min_count) + ")",
                         pv.set_value(n, v));
      }
      if (p->list_max_count > 0) {
        std::vector<double> l(p->list_max_count + 1, inside);
        auto v = typed(SACCADE_PARAM_FLOAT_LIST);
        v.list = l.data();
        v.count = p->list_max_count + 1;
        host::ParamValues pv(*d);
        r.expect_refused(n, "a list of " + std::to_string(v.count) + " elements (maximum " +
                                std::to_string(p->list_max_count) + ")",
                         pv.set_value(n, v));
      }
    }
    // Every boundary is a legal value: the host must accept it, and create must either work
    // or refuse it with a message.
    for (const auto& [text, what] : boundaries) {
      host::ParamValues pv = default_params(*d, ctx);
      std::string m = pv.set(n, text);
      if (!m.empty()) {
        create_problems.push_back("param '" + n + "': the " + what + " value " + text +
                                  " is legal but was refused: " + m);
        continue;
      }
      ++creates;
      breadcrumb("create with " + n + " = " + text + " (the " + what + " value)");
      auto problem = try_create(ctx, pv, "create with " + n + "=" + text);
      if (!problem.empty()) create_problems.push_back(problem);
    }
  }
  if (!create_problems.empty()) {
    r.problems.insert(r.problems.end(), create_problems.begin(), create_problems.end());
  }
  const std::string created = std::to_string(creates) + " create(s) with boundary values";
  if (r.tried == 0 && r.problems.empty() && creates > 0)
    return pass("no bounded param to push out of range; " + created);
  return r.verdict(created);
}

Verdict params_ill_typed(Context& ctx) {
  const auto* d = host_descriptor(ctx);
  Refusals r;
  for (uint32_t i = 0; i < d->param_count; ++i) {
    const auto* p = d->params[i];
    std::string n = p->name;
    auto text = [&](const std::string& t) {
      host::ParamValues pv(*d);
      r.expect_refused(n, "the text '" + t + "'", pv.set(n, t));
    };
    auto value = [&](int32_t type, const std::string& what) {
      host::ParamValues pv(*d);
      auto v = typed(type);
      v.s = "x";
      r.expect_refused(n, what, pv.set_value(n, v));
    };
    switch (p->type) {
      case SACCADE_PARAM_INT: text("abc"); text("1.5"); text("3x"); break;
      case SACCADE_PARAM_FLOAT: text("abc"); text("1.0x"); break;
      case SACCADE_PARAM_BOOL: text("maybe"); text("2"); break;
      case SACCADE_PARAM_ENUM: value(SACCADE_PARAM_FLOAT, "a float value"); break;
      case SACCADE_PARAM_FLOAT_LIST: text("[1, abc]"); value(SACCADE_PARAM_STRING, "a string value"); break;
      case SACCADE_PARAM_STRING:
      case SACCADE_PARAM_PATH: value(SACCADE_PARAM_INT, "an int value"); break;
      default: break;
    }
  }
  return r.verdict(d->param_count ? "" : "the node has no params");
}

Verdict params_unknown(Context& ctx) {
  const auto* d = host_descriptor(ctx);
  Refusals r;
  const std::string bogus = "zz_no_such_param";
  {
    host::ParamValues pv(*d);
    r.expect_refused(bogus, "an unknown param", pv.set(bogus, "1"));
  }
  {
    host::ParamValues pv(*d);
    auto v = typed(SACCADE_PARAM_INT);
    v.i = 1;
    r.expect_refused(bogus, "an unknown typed param", pv.set_value(bogus, v));
  }
  if (d->param_count > 0 && d->params[0]->name) {
    std::string upper = d->params[0]->name;
    for (auto& c : upper) c = char(toupper(c));
    if (upper != d->params[0]->name) {
      host::ParamValues pv(*d);
      r.expect_refused(upper, "a differently-cased name", pv.set(upper, "1"));
    }
  }
  return r.verdict("");
}

}  // namespace

void add_library_checks(std::vector<CheckDef>& defs) {
  defs.push_back({"library.loads", false,
                  "dlopen with RTLD_NOW, entry symbol, init, factory; the host loads it",
                  library_loads});
  defs.push_back({"library.exports", false,
                  "the dynamic symbol table exports only saccade_entry", library_exports});
  defs.push_back({"library.abi_version", false,
                  "the ABI version is one this host accepts", library_abi_version});
  defs.push_back({"library.init_twice", false,
                  "init/deinit are re-entrant and reference-counted", library_init_twice});
  defs.push_back({"descriptor.unique_ids", false, "node ids are unique within the library",
                  descriptor_unique_ids});
  defs.push_back({"descriptor.fields", true,
                  "mandatory fields, id charset, SemVer, kind, ports", descriptor_fields});
  defs.push_back({"descriptor.params", true,
                  "param descriptors: finite bounds, default within range, enum labels",
                  descriptor_params});
  defs.push_back({"params.out_of_range", true,
                  "out-of-range values are refused; boundary values create or fail cleanly",
                  params_out_of_range});
  defs.push_back({"params.ill_typed", true, "ill-typed values are refused with a message",
                  params_ill_typed});
  defs.push_back({"params.unknown", true, "unknown param names are refused with a message",
                  params_unknown});
}

}  // namespace saccade::conformance::detail
