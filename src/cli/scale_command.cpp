// walkrun scale: placeholder until the scaling study lands.
#include <iostream>

#include "commands.h"

namespace walkrun::cli {

Command add_scale_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("scale", "Sparse-solve scaling study (being written)");
  return {sub, [] {
            std::cerr << "error: walkrun scale is not implemented yet\n";
            return 1;
          }};
}

}  // namespace walkrun::cli
