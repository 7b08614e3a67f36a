// Runs each conformance check in a forked child process: the child loads the library itself,
// runs one check and writes its verdict to a pipe; the parent enforces the timeout, turns a
// signal into `crashed`, and watches the child's stdout (plugins must never write to it).
#include "internal.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <mutex>
#include <string.h>

namespace saccade::conformance {

using namespace detail;

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::passed: return "passed";
    case Outcome::warning: return "warning";
    case Outcome::skipped: return "skipped";
    case Outcome::failed: return "failed";
    case Outcome::crashed: return "crashed";
    case Outcome::timeout: return "timeout";
  }
  return "unknown";
}

namespace detail {

namespace {
constexpr size_t kCrumbSize = 512;
char* g_crumb = nullptr;  // shared with the parent; set in the child only
}  // namespace

void breadcrumb(const std::string& what) {
  if (!g_crumb) return;
  // The threading check's workers leave crumbs at once: the last whole one wins.
  static std::mutex crumb_mutex;
  std::lock_guard lock(crumb_mutex);
  const size_t n = std::min(what.size(), kCrumbSize - 1);
  std::memcpy(g_crumb, what.data(), n);
  g_crumb[n] = '\0';
}

std::unique_ptr<RawLibrary> RawLibrary::open(const std::string& path, std::string& error) {
  std::unique_ptr<RawLibrary> lib(new RawLibrary);
  lib->handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle_) {
    const char* e = dlerror();
    error = std::string("dlopen(RTLD_NOW) failed: ") + (e ? e : "unknown error");
    return nullptr;
  }
  lib->entry_ = static_cast<const saccade_entry_t*>(dlsym(lib->handle_, SACCADE_ENTRY_SYMBOL));
  if (!lib->entry_) {
    error = path + ": no '" SACCADE_ENTRY_SYMBOL "' symbol: not a Saccade plugin";
    return nullptr;
  }
  const auto& e = *lib->entry_;
  if (e.struct_size < offsetof(saccade_entry_t, get_factory) + sizeof(e.get_factory)) {
    error = path + ": saccade_entry.struct_size = " + std::to_string(e.struct_size) +
            " is smaller than the v1 entry (" + std::to_string(sizeof(saccade_entry_t)) + ")";
    return nullptr;
  }
  if (!e.init || !e.deinit || !e.get_factory) {
    error = path + ": saccade_entry has a NULL init, deinit or get_factory";
    return nullptr;
  }
  if (!e.init(path.c_str())) {
    error = path + ": saccade_entry.init returned false";
    return nullptr;
  }
  lib->initialized_ = true;
  auto* f = static_cast<const saccade_node_factory_t*>(e.get_factory(SACCADE_NODE_FACTORY_ID));
  if (!f) {
    error = path + ": get_factory(\"" SACCADE_NODE_FACTORY_ID "\") returned NULL";
    return nullptr;
  }
  if (f->struct_size < offsetof(saccade_node_factory_t, create) + sizeof(f->create) ||
      !f->count || !f->descriptor || !f->create) {
    error = path + ": the node factory is truncated or has NULL functions";
    return nullptr;
  }
  uint32_t n = f->count(f);
  for (uint32_t i = 0; i < n; ++i) {
    const auto* d = f->descriptor(f, i);
    if (!d) {
      error = path + ": factory descriptor(" + std::to_string(i) + ") returned NULL although count is " +
              std::to_string(n);
      return nullptr;
    }
    lib->descs_.push_back(d);
  }
  return lib;
}

RawLibrary::~RawLibrary() {
  if (initialized_) entry_->deinit();
  if (handle_) dlclose(handle_);
}

RawLibrary* Context::raw() {
  if (!raw_tried_) {
    raw_tried_ = true;
    raw_ = RawLibrary::open(library_path, raw_error_);
  }
  return raw_.get();
}

const saccade_node_descriptor_t* Context::raw_descriptor() {
  auto* r = raw();
  if (!r || node_index < 0 || size_t(node_index) >= r->descriptors().size()) return nullptr;
  return r->descriptors()[size_t(node_index)];
}

std::shared_ptr<const host::NodeInfo> Context::node_info() {
  if (!host_tried_) {
    host_tried_ = true;
    try {
      lib_ = host::Library::open(library_path);
      if (node_index >= 0 && size_t(node_index) < lib_->descriptors().size()) {
        auto info = std::make_shared<host::NodeInfo>();
        info->descriptor = lib_->descriptors()[size_t(node_index)];
        info->library = lib_;
        info_ = info;
      } else {
        host_error_ = "the host sees fewer nodes than the factory count";
      }
    } catch (const std::exception& e) {
      host_error_ = e.what();
    }
  }
  return info_;
}

const std::vector<CheckDef>& check_defs() {
  static const std::vector<CheckDef> defs = [] {
    std::vector<CheckDef> d;
    add_library_checks(d);
    add_node_checks(d);
    add_extension_checks(d);
    return d;
  }();
  return defs;
}

}  // namespace detail

const std::vector<CheckInfo>& checks() {
  static const std::vector<CheckInfo> infos = [] {
    std::vector<CheckInfo> v;
    for (const auto& d : check_defs()) v.push_back({d.name, d.per_node, d.summary});
    return v;
  }();
  return infos;
}

bool matches(const std::string& pattern, const std::string& check) {
  if (pattern.empty()) return true;
  if (pattern.find_first_of("*?[") == std::string::npos)
    return check == pattern || check.rfind(pattern + ".", 0) == 0 || check.rfind(pattern, 0) == 0;
  return fnmatch(pattern.c_str(), check.c_str(), 0) == 0;
}

bool has_failures(const std::vector<CheckResult>& results) {
  for (const auto& r : results)
    if (r.outcome == Outcome::failed || r.outcome == Outcome::crashed ||
        r.outcome == Outcome::timeout)
      return true;
  return false;
}

namespace {

std::string signal_description(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  const char* text = strsignal(sig);
  std::string s = abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
  if (text) s += std::string(" (") + text + ")";
  return s;
}

void write_all(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;
    }
    done += size_t(n);
  }
}

// Trims captured output for a message: printable, one line, bounded.
std::string excerpt(const std::string& s, size_t max, bool tail) {
  std::string t = s;
  if (t.size() > max) t = tail ? "..." + t.substr(t.size() - max) : t.substr(0, max) + "...";
  for (auto& c : t)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    else if (static_cast<unsigned char>(c) < 0x20) c = '?';
  while (!t.empty() && t.back() == ' ') t.pop_back();
  return t;
}

// The most telling line of a child's stderr (a sanitizer's verdict, std::terminate's message),
// or else its tail.
std::string stderr_summary(const std::string& err) {
  for (const char* key : {"ERROR: AddressSanitizer", "runtime error:", "terminate called",
                          "WARNING: ThreadSanitizer", "ERROR: LeakSanitizer"}) {
    auto at = err.find(key);
    if (at == std::string::npos) continue;
    auto begin = err.rfind('\n', at);
    begin = begin == std::string::npos ? 0 : begin + 1;
    auto end = err.find('\n', at);
    std::string line = err.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    // std::terminate prints the exception's what() on the next line.
    if (std::string(key) == "terminate called" && end != std::string::npos) {
      auto next = err.find('\n', end + 1);
      line += " " + err.substr(end + 1, next == std::string::npos ? std::string::npos : next - end - 1);
    }
    return excerpt(line, 400, false);
  }
  return excerpt(err, 400, true);
}

struct ChildOutput {
  Verdict verdict;
  std::string stdout_bytes;
};

// Forks, runs `body` in the child (its return value is written to the result pipe as JSON),
// and waits up to `timeout_s`.
ChildOutput run_in_child(const std::function<nlohmann::json()>& body, double timeout_s) {
  int result_pipe[2], out_pipe[2], err_pipe[2];
  if (pipe2(result_pipe, O_CLOEXEC) != 0 || pipe2(out_pipe, O_CLOEXEC) != 0 ||
      pipe2(err_pipe, O_CLOEXEC) != 0)
    return {fail(std::string("cannot create pipes: ") + strerror(errno)), {}};
  auto* crumb = static_cast<char*>(mmap(nullptr, detail::kCrumbSize, PROT_READ | PROT_WRITE,
                                         MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  if (crumb == MAP_FAILED) crumb = nullptr;
  if (crumb) crumb[0] = '\0';
  fflush(stdout);
  fflush(stderr);
  pid_t pid = fork();
  if (pid < 0) return {fail(std::string("fork failed: ") + strerror(errno)), {}};
  if (pid == 0) {
    setpgid(0, 0);
    ::close(result_pipe[0]);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    signal(SIGPIPE, SIG_DFL);
    detail::g_crumb = crumb;
    std::string text;
    try {
      text = body().dump();
    } catch (const std::exception& e) {
      text = nlohmann::json{{"outcome", "failed"},
                            {"message", std::string("an exception escaped: ") + e.what()}}
                 .dump();
    } catch (...) {
      text = nlohmann::json{{"outcome", "failed"},
                            {"message", "an exception of unknown type escaped"}}
                 .dump();
    }
    fflush(stdout);
    write_all(result_pipe[1], text);
    _exit(0);
  }
  ::close(result_pipe[1]);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);

  std::string result, out, err;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool timed_out = false;
  int open_fds = 3;
  int fds[3] = {result_pipe[0], out_pipe[0], err_pipe[0]};
  std::string* sinks[3] = {&result, &out, &err};
  while (open_fds > 0) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                    deadline - std::chrono::steady_clock::now())
                    .count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p[3];
    for (int i = 0; i < 3; ++i) p[i] = {fds[i], POLLIN, 0};
    int r = poll(p, 3, int(std::min<long long>(left, 1000)));
    if (r < 0 && errno != EINTR) break;
    for (int i = 0; i < 3; ++i) {
      if (fds[i] < 0 || !(p[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      ssize_t n = ::read(fds[i], buf, sizeof buf);
      if (n > 0) {
        // Keep the head of stdout and of the result, the tail of stderr.
        if (i == 2) {
          err.append(buf, size_t(n));
          if (err.size() > 16384) err.erase(0, err.size() - 8192);
        } else if (sinks[i]->size() < (1u << 20)) {
          sinks[i]->append(buf, size_t(n));
        }
      } else if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) {
        ::close(fds[i]);
        fds[i] = -1;
        --open_fds;
      }
    }
  }
  if (timed_out) {
    kill(-pid, SIGKILL);
    kill(pid, SIGKILL);
  }
  for (int fd : fds)
    if (fd >= 0) ::close(fd);
  int status = 0;
  // The child may still be exiting (all pipes closed first); a grandchild holding the pipes
  // must not block us forever, hence the bounded wait before the kill.
  while (!timed_out) {
    pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      timed_out = true;
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      break;
    }
    usleep(1000);
  }
  if (timed_out) waitpid(pid, &status, 0);

  std::string doing;
  if (crumb) {
    crumb[detail::kCrumbSize - 1] = '\0';
    if (crumb[0]) doing = std::string(" while: ") + crumb;
    munmap(crumb, detail::kCrumbSize);
  }
  ChildOutput co;
  co.stdout_bytes = out;
  const std::string err_note = err.empty() ? std::string() : "; stderr: " + stderr_summary(err);
  if (timed_out) {
    char t[64];
    snprintf(t, sizeof t, "%g", timeout_s);
    co.verdict = {Outcome::timeout,
                  std::string("did not finish within ") + t + " s (killed)" +
                      (doing.empty() ? "; a node call hangs" : doing) + err_note};
    return co;
  }
  if (WIFSIGNALED(status)) {
    co.verdict = {Outcome::crashed,
                  "the check process was killed by " + signal_description(WTERMSIG(status)) +
                      doing + err_note};
    return co;
  }
  if (result.empty()) {
    int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    co.verdict = {Outcome::crashed,
                  "the check process exited with status " + std::to_string(code) +
                      " before reporting (the plugin called exit/abort, or a sanitizer stopped "
                      "it)" +
                      doing + err_note};
    return co;
  }
  try {
    auto j = nlohmann::json::parse(result);
    std::string o = j.at("outcome").get<std::string>();
    Outcome outcome = Outcome::failed;
    for (Outcome c : {Outcome::passed, Outcome::warning, Outcome::skipped, Outcome::failed,
                      Outcome::crashed, Outcome::timeout})
      if (o == outcome_name(c)) outcome = c;
    co.verdict = {outcome, j.value("message", std::string())};
  } catch (const std::exception& e) {
    co.verdict = fail(std::string("the check process reported garbage: ") + e.what());
  }
  // The child ends with _exit(0) once it has reported; another status is a sanitizer that saw
  // something and let the check go on (ThreadSanitizer by default), which a pass must not hide.
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0 && (co.verdict.outcome == Outcome::passed ||
                    co.verdict.outcome == Outcome::warning ||
                    co.verdict.outcome == Outcome::skipped))
    co.verdict = fail("the check reported '" + std::string(outcome_name(co.verdict.outcome)) +
                      "' but its process then exited with status " + std::to_string(code) +
                      " (a sanitizer's report?)" + err_note);
  return co;
}

nlohmann::json verdict_json(const Verdict& v) {
  return {{"outcome", outcome_name(v.outcome)}, {"message", v.message}};
}

Verdict run_check_here(const CheckDef& def, Context& ctx) {
  try {
    return def.fn(ctx);
  } catch (const CheckFailure& e) {
    return fail(e.what());
  } catch (const CheckSkip& e) {
    return skip(e.what());
  }
}

CheckResult run_one(const CheckDef& def, const std::string& path, int index,
                    const std::string& id, const Options& options) {
  auto t0 = std::chrono::steady_clock::now();
  auto co = run_in_child(
      [&] {
        Context ctx;
        ctx.library_path = path;
        ctx.node_index = index;
        ctx.node_id = id;
        if (index >= 0) {
          ctx.params = options.params;
          set_given_inputs(options.inputs);
        }
        return verdict_json(run_check_here(def, ctx));
      },
      options.timeout_s);
  CheckResult r;
  r.check = def.name;
  r.node = id;
  r.outcome = co.verdict.outcome;
  r.message = co.verdict.message;
  if (!co.stdout_bytes.empty()) {
    std::string note = "the plugin wrote " + std::to_string(co.stdout_bytes.size()) +
                       " bytes to stdout (plugins must never write to stdout; use host->log): \"" +
                       excerpt(co.stdout_bytes, 120, false) + "\"";
    if (r.outcome == Outcome::passed || r.outcome == Outcome::warning ||
        r.outcome == Outcome::skipped) {
      r.outcome = Outcome::failed;
      r.message = note + (r.message.empty() ? "" : "; " + r.message);
    } else {
      r.message += "; " + note;
    }
  }
  r.duration_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

std::vector<CheckResult> run(const std::filesystem::path& library, const Options& options) {
  if (!options.params.empty() && options.node.empty())
    throw std::invalid_argument("conformance: param values need one node (Options::node)");
  if (!options.inputs.empty() && options.node.empty())
    throw std::invalid_argument("conformance: input files need one node (Options::node)");
  std::vector<CheckResult> results;
  const std::string path = std::filesystem::absolute(library).string();

  for (const auto& def : check_defs())
    if (!def.per_node && matches(options.pattern, def.name))
      results.push_back(run_one(def, path, -1, "", options));

  // Discover the nodes in a child too: even reading descriptors runs plugin code.
  auto t0 = std::chrono::steady_clock::now();
  auto co = run_in_child(
      [&] {
        std::string error;
        auto raw = RawLibrary::open(path, error);
        if (!raw) return nlohmann::json{{"outcome", "failed"}, {"message", error}};
        nlohmann::json ids = nlohmann::json::array();
        for (const auto* d : raw->descriptors()) ids.push_back(d->id ? d->id : "");
        return nlohmann::json{{"outcome", "passed"}, {"message", ids.dump()}};
      },
      options.timeout_s);
  std::vector<std::string> ids;
  bool discovered = false;
  if (co.verdict.outcome == Outcome::passed) {
    try {
      for (const auto& id : nlohmann::json::parse(co.verdict.message)) ids.push_back(id);
      discovered = true;
    } catch (const std::exception&) {
    }
  }
  bool any_node_check = false;
  for (const auto& def : check_defs())
    if (def.per_node && matches(options.pattern, def.name)) any_node_check = true;
  if (!any_node_check) return results;
  if (!discovered) {
    CheckResult r;
    r.check = "nodes";
    r.outcome = co.verdict.outcome == Outcome::passed ? Outcome::failed : co.verdict.outcome;
    r.message = "cannot list the library's nodes, so no node was checked: " + co.verdict.message;
    r.duration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    results.push_back(r);
    return results;
  }
  bool node_found = options.node.empty();
  for (size_t i = 0; i < ids.size(); ++i) {
    std::string id = ids[i].empty() ? "#" + std::to_string(i) : ids[i];
    if (!options.node.empty() && id != options.node) continue;
    node_found = true;
    for (const auto& def : check_defs())
      if (def.per_node && matches(options.pattern, def.name))
        results.push_back(run_one(def, path, int(i), id, options));
  }
  if (!node_found) {
    CheckResult r;
    r.check = "nodes";
    r.node = options.node;
    r.outcome = Outcome::failed;
    r.message = "the library " + path + " has no node '" + options.node + "'";
    results.push_back(r);
  }
  if (ids.empty()) {
    CheckResult r;
    r.check = "nodes";
    r.outcome = Outcome::warning;
    r.message = "the library declares no nodes";
    results.push_back(r);
  }
  return results;
}

}  // namespace saccade::conformance
