// serve(): the emulators' ports on threads, stopped by SIGINT/SIGTERM (through a self-pipe, the
// one thing a signal handler may safely do) or by the end of stdin; and the generic flags.
#include "serve.hpp"

#include <saccade/host/cli_checks.hpp>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <memory>
#include <thread>

namespace saccade::emulate {

namespace {

int g_signal_pipe[2] = {-1, -1};

extern "C" void on_stop_signal(int) {
  const char byte = 1;
  [[maybe_unused]] ssize_t written = ::write(g_signal_pipe[1], &byte, 1);
}

// Stdin's end means "stop" only when someone holds its other end: a pipe, a socket or a
// terminal we are in the foreground of (ctrl-D; reading it from the background would stop us
// with SIGTTIN). /dev/null or a file would end at once.
bool stdin_can_stop() {
  struct stat info {};
  if (::fstat(STDIN_FILENO, &info) != 0) return false;
  if (::isatty(STDIN_FILENO)) return ::tcgetpgrp(STDIN_FILENO) == ::getpgrp();
  return S_ISFIFO(info.st_mode) || S_ISSOCK(info.st_mode);
}

// SIGINT and SIGTERM write to the self-pipe from now on.
void catch_stop_signals() {
  if (::pipe2(g_signal_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("saccade-emulate: pipe: ") + std::strerror(errno));
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

// Blocks until SIGINT, SIGTERM or (when watched) the end of stdin.
void wait_for_stop(bool watch_stdin) {
  for (;;) {
    pollfd fds[2] = {{g_signal_pipe[0], POLLIN, 0}, {STDIN_FILENO, POLLIN, 0}};
    int ready = ::poll(fds, watch_stdin ? 2 : 1, -1);
    if (ready < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[0].revents & POLLIN) return;
    if (watch_stdin && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) {
      char scratch[256];
      ssize_t got = ::read(STDIN_FILENO, scratch, sizeof scratch);
      if (got == 0 || (got < 0 && errno != EINTR && errno != EAGAIN)) return;
    }
  }
}

std::string flag_of(Fault fault) {
  std::string flag = std::string("--") + device::fault_name(fault);
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

}  // namespace

void add_serve_options(CLI::App& command, ServeOptions& options) {
  command.add_option("--listen", options.listen,
                     "Where to serve: tcp://127.0.0.1:PORT (0: any free port) or pty (a "
                     "pseudo-terminal; its /dev/pts path is printed)")
      ->capture_default_str();
  auto probability = CLI::Range(0.0, 1.0);
  command.add_option("--garbage", options.faults.garbage,
                     "Probability per reply of 1-8 random bytes sent before it")
      ->check(probability);
  command.add_option("--truncate", options.faults.truncate,
                     "Probability per reply of sending only a prefix of it")
      ->check(probability);
  command.add_option("--late", options.faults.late,
                     "Probability per reply of delaying it by --late-ms")
      ->check(probability);
  command.add_option("--late-ms", options.faults.late_ms, "Delay of a late reply, ms")
      ->check(cli_checks::whole_number(0, INT32_MAX))
      ->capture_default_str();
  command.add_option("--disconnect-after", options.faults.disconnect_after,
                     "Drop each connection after N replies, then be away for --down-ms (0: never)")
      ->check(cli_checks::whole_number(0, INT32_MAX));
  command.add_option("--down-ms", options.faults.down_ms,
                     "How long the device is away after a drop: connections refused (tcp), "
                     "input ignored (pty), ms")
      ->check(cli_checks::whole_number(0, INT32_MAX))
      ->capture_default_str();
  command.add_option("--seed", options.faults.seed, "Seed of the fault dice")
      ->capture_default_str();
  command.add_flag("--ignore-stdin", options.ignore_stdin,
                   "Keep serving when stdin ends (stop with SIGINT/SIGTERM only)");
}

void add_fault_option(CLI::App& command, ServeOptions& options, Fault fault,
                      const std::string& description) {
  double* target = fault == Fault::corrupt_crc   ? &options.faults.corrupt_crc
                   : fault == Fault::error_reply ? &options.faults.error_reply
                   : fault == Fault::wrong_layout ? &options.faults.wrong_layout
                   : fault == Fault::garbage     ? &options.faults.garbage
                   : fault == Fault::truncate    ? &options.faults.truncate
                   : fault == Fault::late        ? &options.faults.late
                                                 : nullptr;
  if (!target)
    throw std::logic_error(std::string("add_fault_option: ") + device::fault_name(fault) +
                           " has no probability");
  command.add_option(flag_of(fault), *target, description)->check(CLI::Range(0.0, 1.0));
}

int serve(const std::vector<Service>& services, Faults& faults, const ServeOptions& options) {
  // A client gone mid-write must end its session with EPIPE, not the process with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  // Before the "listening" line: whoever reads it may signal us at once.
  catch_stop_signals();
  std::vector<std::unique_ptr<device::LoopbackServer>> servers;
  std::string line = "listening on";
  for (const Service& service : services) {
    try {
      servers.push_back(std::make_unique<device::LoopbackServer>(
          service.listen, service.faults ? *service.faults : faults));
    } catch (const std::exception& e) {
      throw std::runtime_error((service.label.empty() ? std::string() : service.label + " port: ") +
                               e.what());
    }
    line += " " + (service.label.empty() ? "" : service.label + "=") + servers.back()->address();
  }
  std::cout << line << std::endl;  // endl: the tests wait for this line

  std::vector<std::thread> threads;
  for (size_t i = 0; i < services.size(); ++i)
    threads.emplace_back([&, i] { servers[i]->run(services[i].session); });
  wait_for_stop(!options.ignore_stdin && stdin_can_stop());
  for (auto& server : servers) server->stop();
  for (auto& thread : threads) thread.join();

  uint64_t connections = 0;
  for (auto& server : servers) connections += server->connections();
  std::cout << faults.summary() << " (replies " << faults.replies() << ", connections "
            << connections << ")" << std::endl;
  return 0;
}

}  // namespace saccade::emulate
