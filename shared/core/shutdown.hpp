// Orderly stop on SIGINT and SIGTERM.
//
// install() sets handlers that only record the request and wake any thread
// blocked in wait_for() (through a self-pipe, which is async-signal-safe).
// Main loops sleep with wait_for(period) and leave when it returns true, so a
// node stops within one period and runs all its destructors: DDS entities are
// deleted and the shared-memory files in /dev/shm removed.
#pragma once

#include <chrono>

namespace tandem::core {

class Shutdown {
 public:
  // Installs the handlers (once per process; later calls do nothing).
  static void install();
  // True once a signal arrived.
  static bool requested();
  // Sleeps up to `timeout`, waking early on a stop request. Returns requested().
  static bool wait_for(std::chrono::nanoseconds timeout);
  // The signal that asked for the stop (0 when none).
  static int signal_number();
};

}  // namespace tandem::core
