#pragma once
// StopSignals: SIGINT and SIGTERM are remembered, not acted on, for the life of the object, so
// that a long command (dem, sweep) can stop cleanly: save what can be resumed, then exit 130.
// When the object ends, the previous handlers come back (the front end's clean-up of
// temporary files, io/OutputPath.hpp). One object at a time.
namespace granlc::cli {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal received since the object was made (SIGINT or SIGTERM), 0 if none.
  static int received();
};

}  // namespace granlc::cli
