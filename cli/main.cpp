// granlc: the executable. Everything but the commands themselves is in the
// granlc_cli_driver library (cli/driver/); the commands (cli/*Command.cpp) are compiled
// into this executable so that their static registrars are always linked.
#include <iostream>

#include "cli/driver/Driver.hpp"
#include "io/OutputPath.hpp"

int main(int argc, char** argv) {
  // A signal that kills the process first removes its temporary result files.
  granlc::io::installSignalCleanup();
  return granlc::cli::runGranlc(argc, argv, std::cout, std::cerr);
}
