// waymark-cli: Waymark's headless tools.
#include <iostream>
#include <string>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "common/cli_table.h"

namespace {

/// The commands that read images: decoding, the benchmarks on photos, sheets, the ceiling's codes.
const std::vector<waymark::DocRow>& visionCommands() {
  static const std::vector<waymark::DocRow> rows = {
      {"decode [--backend seed|zbar|zxing|auto] [--profile FILE] [--paper] [--repeat N] [--trace] "
       "[--json] IMAGE...",
       "Decode every QR code in each image; with --json one object per image line, in input "
       "order. Exit status 0 when every image decoded, 1 when some did not, 2 on a usage error."},
      {"decode --passes [--profile FILE] [--paper]", "Print the seed pipeline's retry order."},
      {"bench --corpus DIR [--repeat N] [--backends LIST] [--profile P] [--failures] [--stages] "
       "[--per-image]",
       "Compare the decoders on a corpus described by DIR/manifest.tsv (one code's text per "
       "line of an image's expected file) or DIR/manifest.jsonl (sheet's), all in one run; "
       "a text read twice or where no code is labelled counts as an extra; times "
       "relative to seed and to zxing (the backends' runs interleaved image by image); --stages "
       "adds where seed's time goes, per stage; --per-image lists each image's time and reads, "
       "slowest first."},
      {"sheet --out DIR [--codes N] [--versions A-B] [--images K] [--module-px M] [--level "
       "L|M|Q|H] [--jpeg Q] [--bend PCT] [--flat] [--seed S]",
       "Pages of N codes (60 by default, up to 400) of versions A-B (1-10 by default, any of "
       "1-40; one number for one version) with known texts, photographed: "
       "turned, in perspective, the page bent, blurred, lit unevenly, with glare, noise and JPEG "
       "(quality Q, else 60-95 per image); the page bows by up to PCT % of its height (3; 0 lies "
       "flat; up to 20); --flat writes the pages as printed, unphotographed. M pixels per "
       "module at the least (4 by default, 1-16). Writes K images (20) into DIR, which must not "
       "hold a corpus already: every code's text and corners in manifest.jsonl (a corpus for "
       "bench) and each image's texts one per line in its .txt. Exit status 2 on a usage error, "
       "1 when a file cannot be written."},
      {"locate --camera FILE --mount X,Y,Z,R,P,Y [--landmarks FILE] [--ceiling-height-m H] "
       "[--method full|paper] [--json] IMAGE...",
       "The robot's pose from the ceiling codes in each image."},
      {"calibrate --images DIR --board COLSxROWS --square-m S [--terms auto|k1k2|k3|full] --out "
       "camera.yaml",
       "Intrinsic calibration from chessboard views; RMS and per-view errors; ROS camera_info "
       "YAML out."},
      {"landmarks (--rows R --cols C [--spacing-m 1.40] [--size-m 0.12] [--origin X,Y] [--yaw DEG] "
       "| --map MAP.yaml) [--id-only] --out DIR",
       "Landmark payloads, a landmark map and printable sheets at true scale: a grid, or every "
       "code of a landmark map (a survey's: its positions go into the payloads). --id-only "
       "prints plain codes (WM:<id>) whose positions a survey will give."},
      {"bench-loc [--world FILE] [--frames N] [--speed-mps V] [--res WxH] [--fps F] [--profile P] "
       "[--map MAP.yaml | --map tape:SIGMA_CM[:SEED]] [--map-frame] [--stages] [--save DIR] "
       "[--json]",
       "The ceiling-localization benchmark in the simulator: paper, full and fused side by side; "
       "--res puts a camera of that size behind the same lens, --stages adds the per-stage "
       "table, --save writes the missed, slow and far-off frames as PNG. --map localizes on "
       "another landmark map than the world's own (a survey's, or the world's codes as a tape "
       "measure of that sigma gives them), against the same truth; --map-frame takes the truth "
       "into the map's own frame (the rigid fit of the world's codes onto the map's), as a robot "
       "guided by that map alone sees it."},
  };
  return rows;
}

/// The commands that drive the simulator, record and survey.
const std::vector<waymark::DocRow>& robotCommands() {
  static const std::vector<waymark::DocRow> rows = {
      {"navigate [--world FILE] --goal X,Y[,YAW] [--drop-box] [--json]",
       "Go to a goal in the simulator (laser map, Dijkstra, DWA)."},
      {"bench-nav [--runs N] [--seed S] [--json]", "The navigation benchmark."},
      {"experiment wall [--trials 179] [--seed S] [--controller paper|proportional|both] [--world "
       "FILE] [--set group.key=value]... [--failures] [--json]",
       "The wall-target experiment in the simulator, trial by trial, against the paper's "
       "figures."},
      {"map [--world FILE] --out DIR",
       "Drive the simulator along a route and save the laser map (ROS map_server PGM + YAML)."},
      {"record [--world FILE] [--route lawnmower|mission] [--duration S] [--fps F] [--profile P | "
       "--paper] [--compression zstd|lz4|none] [--record-images raw|png|jpeg[:Q]] [--min-free MB] "
       "(--out FILE.mcap | --bag DIR)",
       "Record a simulator session as ROS 2 messages in an MCAP file (cameras, laser, odometry, "
       "tf, /tf_static and camera_info first, map, plan, /cmd_vel, /rosout, ground truth). "
       "--route mission records wall-target trials through the console's mission driver, with "
       "the mission's events and commands. --record-images keeps frames as png (lossless, the "
       "default), jpeg at quality Q (default 90) as sensor_msgs/CompressedImage on "
       "/CAMERA/image_raw/compressed, or raw. --bag DIR writes a rosbag2 directory "
       "(DIR/DIR_0.mcap and metadata.yaml); DIR must not exist. --min-free MB (default 256): "
       "below this much free disk the recording does not start, or stops with a whole, indexed "
       "file (exit status 1)."},
      {"info [--verify] FILE.mcap",
       "Channels, schemas, message counts, duration and compression of a recording, and what a "
       "damaged or cut-short file lost (exit status 1 then)."},
      {"replay FILE.mcap --bench [--profile P | --paper] [--world FILE] [--json]",
       "Decode and localize every recorded ceiling frame again with the settings given; print "
       "the codes gained and lost against the recording and the pose error against the "
       "recorded ground truth."},
      {"recover IN.mcap OUT.mcap",
       "Rewrite a recording cut short (killed, a power cut) as a whole, indexed MCAP: every "
       "message of every complete chunk, with its schemas, channels and their metadata. OUT "
       "must not be IN."},
      {"bench-record [--seconds S] [--compression C] [--record-images raw|png|jpeg[:Q]] [--out "
       "FILE]",
       "Recording throughput, CPU cost, size per minute and seek times for two 640x480 cameras "
       "at 30 fps. With png or jpeg frames it then compares the encoders on the same frames: "
       "OpenCV's against libpng's row filters (each checked lossless), or jpeg's baseline "
       "against optimized tables, and gives the floor for any lossless coder: the cameras' "
       "noise, measured between two renders of one view."},
      {"survey (REC.mcap | --route lawnmower [--duration S] [--fps F] [--lane-m M]) [--world FILE] "
       "[--anchor "
       "ID=X,Y,YAW]... [--payload-sigma-cm S] [--profile P] [--out MAP.yaml] [--report FILE] "
       "[--json]",
       "Build the landmark map from the robot's own views: every ceiling frame of a recording "
       "(or of a drive in the simulator) decoded, and the robot's poses, the codes' poses and the "
       "odometry's scale errors solved together (Ceres). --anchor fixes a code (else the first "
       "code seen is fixed at its payload's pose); --lane-m sets the lawnmower's lane spacing "
       "(default "
       "1.2 m); --payload-sigma-cm joins the payloads' "
       "positions as measurements of that sigma. Writes the map with each code's sigma, and a "
       "report: sigma, views, sides, residuals, what to drive; against the world's codes when "
       "they are known (the simulator)."},
      {"bench-mapcheck [REC.mcap --map MAP.yaml | [--world FILE] [--move ID=DX,DY]... [--turn "
       "ID=DEG]... [--duration S] [--lane-m M]] [--map MAP.yaml] [--json]",
       "The map check against codes that moved: in the simulator, codes moved (metres) and "
       "turned (degrees) while the map keeps them; the lawnmower drive (600 s by default) "
       "through localization and the map check; how long after the robot first saw each "
       "altered code it was flagged, and every false alarm. Exit status 1 unless every altered "
       "code was flagged and no other."},
      {"help", "This text (also --help; --version prints the version)."},
  };
  return rows;
}

/// Every command: its synopsis and what it does. usage(), the man page's COMMANDS and the
/// README's list are made from it (--help-options=roff|markdown; scripts/gen-option-docs).
const std::vector<waymark::DocRow>& commands() {
  static const std::vector<waymark::DocRow> rows = [] {
    std::vector<waymark::DocRow> r = visionCommands();
    r.insert(r.end(), robotCommands().begin(), robotCommands().end());
    return r;
  }();
  return rows;
}

void usage(std::ostream& o) {
  o << "usage: waymark-cli COMMAND [OPTIONS]\n\ncommands:\n"
    << waymark::renderRows(commands(), waymark::DocFormat::kHelp);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return waymark::cli::kExitUsage;
  }
  const std::string cmd = argv[1];
  if (argc >= 3 && (std::string(argv[2]) == "--help" || std::string(argv[2]) == "-h")) {
    // Every command's own help: its rows of the list above (bench-loc --help, say).
    std::vector<waymark::DocRow> rows;
    for (const waymark::DocRow& r : commands())
      if (r.term.rfind(cmd + " ", 0) == 0 || r.term == cmd) rows.push_back(r);
    if (!rows.empty()) {
      std::cout << "usage: waymark-cli\n" << waymark::renderRows(rows, waymark::DocFormat::kHelp);
      return 0;
    }
  }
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
  if (cmd == "survey") return waymark::cli::runSurvey(argc, argv, 2);
  if (cmd == "bench-mapcheck") return waymark::cli::runBenchMapCheck(argc, argv, 2);
  if (cmd == "sheet") return waymark::cli::runSheet(argc, argv, 2);
  if (cmd == "--version") {
    std::cout << "waymark-cli " << WAYMARK_VERSION << "\n";
    return 0;
  }
  if (cmd == "--help-options")
    return waymark::printRows(commands(), argc == 3 ? argv[2] : "", "waymark-cli", std::cout,
                              std::cerr);
  if (cmd == "help" || cmd == "--help" || cmd == "-h") {
    usage(std::cout);
    return 0;
  }
  std::cerr << "waymark-cli: unknown command '" << cmd << "'\n";
  usage(std::cerr);
  return waymark::cli::kExitUsage;
}
