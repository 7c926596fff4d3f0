// vsonar print-config: the effective config, defaults filled in (SPEC §3).
#include <iostream>

#include "command.hpp"

namespace vsonar::tools {

void addPrintConfigCommand(CLI::App& app) {
  auto args = std::make_shared<ConfigArgs>();
  CLI::App* cmd = app.add_subcommand(
      "print-config",
      "Print the effective config (file + --set + defaults) as YAML that loads back unchanged");
  addConfigOptions(*cmd, *args);
  cmd->callback([args] { std::cout << io::toYaml(loadConfigOrThrow(*args).config); });
}

}  // namespace vsonar::tools
