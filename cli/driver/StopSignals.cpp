// Implementation of cli/driver/StopSignals.hpp (sigaction; the handler only stores the signal).
#include "cli/driver/StopSignals.hpp"

#include <csignal>

namespace granlc::cli {

namespace {

volatile std::sig_atomic_t gReceived = 0;
struct sigaction gOldInt {}, gOldTerm {};

extern "C" void granlcRememberStop(int sig) { gReceived = sig; }

}  // namespace

StopSignals::StopSignals() {
  gReceived = 0;
  struct sigaction sa {};
  sa.sa_handler = granlcRememberStop;
  sa.sa_flags = SA_RESTART;  // file I/O and waits go on; the loops poll received()
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &gOldInt);
  sigaction(SIGTERM, &sa, &gOldTerm);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &gOldInt, nullptr);
  sigaction(SIGTERM, &gOldTerm, nullptr);
}

int StopSignals::received() { return gReceived; }

}  // namespace granlc::cli
