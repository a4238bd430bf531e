// `gale backends`: list every backend and whether this build compiled it.

#include <iostream>

#include "commands.h"
#include "gale/backends/registry.h"

namespace gale::cli {

Command addBackendsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("backends", "List the backends and which are compiled");
  return {cmd, [] {
            for (const BackendEntry& e : backendTable())
              std::cout << e.name << (e.create ? "" : " (not compiled)") << "  " << e.description
                        << '\n';
            return 0;
          }};
}

}  // namespace gale::cli
