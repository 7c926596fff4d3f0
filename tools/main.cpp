// The vsonar command: one subcommand per verb (SPEC §4).
#include <opencv2/core/utils/logger.hpp>

#include <iostream>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "command.hpp"

#ifndef VSONAR_VERSION
#define VSONAR_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace vsonar::tools;
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
#ifdef __GLIBC__
  // Pictures and video frames are a few MB each: glibc would mmap and unmap
  // every one, and the page faults cost 4x the drawing (measured on vsonar sim's
  // video frames: 23 ms -> 5 ms). Keep such blocks in the heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif

  CLI::App app{
      "vsonar: visual sonar, a camera-only range sensor with memory (Lenser & Veloso).\n"
      "Run `vsonar SUBCOMMAND --help` for the options of one subcommand."};
  app.set_version_flag("--version", VSONAR_VERSION);
  app.require_subcommand(1);
  addTrainCommand(app);
  addTrainMaskCommand(app);
  addClassifyCommand(app);
  addDetectCommand(app);
  addRunCommand(app);
  addSimCommand(app);
  addDatasetCommand(app);
  addEvalCommand(app);
  addPrintConfigCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: to stdout
    std::string what = e.what();
    for (char& c : what) c = c == '\n' ? ' ' : c;
    // "A subcommand is required" also when the word given is none: name it.
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-')
      what = std::string("unknown command '") + argv[1] + "'";
    std::string help = "vsonar --help";
    for (const CLI::App* sub : app.get_subcommands())
      help = "vsonar " + sub->get_name() + " --help";
    std::cerr << "vsonar: error: " << what << " (see " << help << ")\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "vsonar: error: " << e.what() << "\n";
    return 2;
  } catch (const RuntimeError& e) {
    std::cerr << "vsonar: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vsonar: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
