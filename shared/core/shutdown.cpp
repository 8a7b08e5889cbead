#include "shared/core/shutdown.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>

namespace tandem::core {

namespace {
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
int g_pipe[2] = {-1, -1};
std::atomic<bool> g_installed{false};

void on_signal(int signo) {
  g_signal.store(signo);
  g_requested.store(true);
  if (g_pipe[1] >= 0) {
    const char byte = 1;
    [[maybe_unused]] ssize_t n = ::write(g_pipe[1], &byte, 1);
  }
}
}  // namespace

void Shutdown::install() {
  bool expected = false;
  if (!g_installed.compare_exchange_strong(expected, true)) return;
  if (::pipe(g_pipe) == 0) {
    for (int fd : g_pipe) {
      ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
      ::fcntl(fd, F_SETFD, FD_CLOEXEC);
    }
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

bool Shutdown::requested() { return g_requested.load(); }

int Shutdown::signal_number() { return g_signal.load(); }

bool Shutdown::wait_for(std::chrono::nanoseconds timeout) {
  if (requested()) return true;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!requested()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      // Sub-millisecond remainder: sleep it off rather than spin.
      const auto rest = until - std::chrono::steady_clock::now();
      if (rest.count() > 0) ::usleep(static_cast<useconds_t>(rest.count() / 1000));
      break;
    }
    if (g_pipe[0] < 0) {
      ::usleep(static_cast<useconds_t>(std::min<long>(left.count(), 10) * 1000));
      continue;
    }
    pollfd fd{g_pipe[0], POLLIN, 0};
    const int ready = ::poll(&fd, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno != EINTR) break;
  }
  return requested();
}

}  // namespace tandem::core
