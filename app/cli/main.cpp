// waymark-cli: Waymark's headless tools.
#include <iostream>
#include <string>

#include "cli/cli_common.h"
#include "cli/commands.h"

namespace {

void usage(std::ostream& o) {
  o << "usage: waymark-cli COMMAND [OPTIONS]\n\n"
       "commands:\n"
       "  decode [--backend seed|zbar|zxing|auto] [--profile FILE] [--paper] [--repeat N] "
       "[--trace]\n"
       "         [--json] IMAGE...      decode QR codes in images\n"
       "  decode --passes [--profile FILE] [--paper]\n"
       "                                 print the seed pipeline's retry order\n"
       "  bench --corpus DIR [--repeat N] [--backends LIST] [--profile P] [--failures] [--stages]\n"
       "                                 compare every decoder on a corpus (manifest.tsv)\n"
       "  locate --camera FILE --mount X,Y,Z,R,P,Y [--landmarks FILE] [--ceiling-height-m H]\n"
       "         [--method full|paper] [--json] IMAGE...   robot pose from ceiling codes\n"
       "  calibrate --images DIR --board COLSxROWS --square-m S [--terms auto|k1k2|k3|full] --out "
       "camera.yaml\n"
       "  landmarks --rows R --cols C [--spacing-m 1.40] [--size-m 0.12] [--origin X,Y]\n"
       "         [--yaw DEG] --out DIR    payloads, landmark map and printable sheets\n"
       "  bench-loc [--world FILE] [--frames N] [--speed-mps V] [--res WxH] [--fps F] [--profile "
       "P]\n"
       "            [--stages] [--save DIR] [--json]\n"
       "                                 the ceiling-localization benchmark in the simulator\n"
       "  navigate [--world FILE] --goal X,Y[,YAW] [--drop-box] [--json]\n"
       "                                 go to a goal in the simulator (laser map, Dijkstra, DWA)\n"
       "  bench-nav [--runs N] [--seed S] [--json]   the navigation benchmark\n"
       "  experiment wall [--trials 179] [--seed S] [--controller paper|proportional|both]\n"
       "         [--world FILE] [--set group.key=value]... [--failures] [--json]\n"
       "                                 the wall-target experiment in the simulator\n"
       "  map [--world FILE] --out DIR   drive the simulator along a route, save the laser map\n"
       "  record [--world FILE] [--route lawnmower] [--duration S] [--fps F] [--profile P | "
       "--paper]\n"
       "         [--compression zstd|lz4|none] [--record-images raw|png|jpeg[:Q]] [--min-free MB]\n"
       "         (--out FILE.mcap | --bag DIR)\n"
       "                                 record a simulator session (ROS 2 messages in MCAP; "
       "--bag:\n"
       "                                 a rosbag2 directory, metadata.yaml and DIR_0.mcap)\n"
       "  info [--verify] FILE.mcap      channels, schemas, counts, duration, compression, damage\n"
       "  replay FILE.mcap --bench [--profile P | --paper] [--world FILE] [--json]\n"
       "                                 decode and localize every recorded frame again; score\n"
       "                                 against what was decoded then and the ground truth\n"
       "  recover IN.mcap OUT.mcap       rewrite a recording cut short as a whole, indexed file\n"
       "  bench-record [--seconds S] [--compression C] [--record-images I] [--out FILE]\n"
       "                                 recording throughput, CPU and size for two cameras\n"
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
  if (cmd == "locate") return waymark::cli::runLocate(argc, argv, 2);
  if (cmd == "calibrate") return waymark::cli::runCalibrate(argc, argv, 2);
  if (cmd == "landmarks") return waymark::cli::runLandmarks(argc, argv, 2);
  if (cmd == "bench-loc") return waymark::cli::runBenchLoc(argc, argv, 2);
  if (cmd == "navigate") return waymark::cli::runNavigate(argc, argv, 2);
  if (cmd == "bench-nav") return waymark::cli::runBenchNav(argc, argv, 2);
  if (cmd == "experiment") return waymark::cli::runExperiment(argc, argv, 2);
  if (cmd == "map") return waymark::cli::runMap(argc, argv, 2);
  if (cmd == "record") return waymark::cli::runRecord(argc, argv, 2);
  if (cmd == "info") return waymark::cli::runInfo(argc, argv, 2);
  if (cmd == "replay") return waymark::cli::runReplay(argc, argv, 2);
  if (cmd == "bench-record") return waymark::cli::runBenchRecord(argc, argv, 2);
  if (cmd == "recover") return waymark::cli::runRecover(argc, argv, 2);
  if (cmd == "--version") {
    std::cout << "waymark-cli " << WAYMARK_VERSION << "\n";
    return 0;
  }
  if (cmd == "help" || cmd == "--help" || cmd == "-h") {
    usage(std::cout);
    return 0;
  }
  std::cerr << "waymark-cli: unknown command '" << cmd << "'\n";
  usage(std::cerr);
  return waymark::cli::kExitUsage;
}
