// walkrun verify: placeholder until the verification suite lands.
#include <iostream>

#include "commands.h"

namespace walkrun::cli {

Command add_verify_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("verify", "Verify a plan (being written)");
  return {sub, [] {
            std::cerr << "error: walkrun verify is not implemented yet\n";
            return 1;
          }};
}

}  // namespace walkrun::cli
