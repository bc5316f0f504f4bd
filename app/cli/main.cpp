// waymark-cli: Waymark's headless tools.
#include <iostream>
#include <string>

#include "cli/cli_common.h"
#include "cli/commands.h"

namespace {

void usage(std::ostream& o) {
  o << "usage: waymark-cli COMMAND [OPTIONS]\n\n"
       "commands:\n"
       "  decode [--backend seed|zbar|zxing|auto] [--profile FILE] [--paper] [--repeat N]\n"
       "         [--json] IMAGE...      decode QR codes in images\n"
       "  bench --corpus DIR [--repeat N] [--backends LIST] [--failures]\n"
       "                                 compare every decoder on a corpus (manifest.tsv)\n"
       "  help                           this text\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return waymark::cli::kExitUsage;
  }
  const std::string cmd = argv[1];
  if (cmd == "decode") return waymark::cli::runDecode(argc, argv, 2);
  if (cmd == "bench") return waymark::cli::runBench(argc, argv, 2);
  if (cmd == "help" || cmd == "--help" || cmd == "-h") {
    usage(std::cout);
    return 0;
  }
  std::cerr << "waymark-cli: unknown command '" << cmd << "'\n";
  usage(std::cerr);
  return waymark::cli::kExitUsage;
}
