// The wall-target identification method as one runner: binarise → finder scan → posture →
// edges/corners → geometric correction → linear revision → sampling → ISO/IEC 18004 decode.
// Returns a trace of every stage's output, counters and time, for the GUI and the tests.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/params.h"
#include "common/status.h"
#include "qr/qr_decoder.h"
#include "vision/binarize.h"
#include "vision/correction.h"
#include "vision/edges.h"
#include "vision/finder_scan.h"
#include "vision/pass_order.h"
#include "vision/posture.h"
#include "vision/revision.h"
#include "vision/sampling.h"

namespace waymark::vision {

struct RetryParams {
  /// When a pass decodes nothing, run another with the other threshold family (adaptive ↔ Otsu).
  bool try_other_threshold = true;
  /// When nothing decodes, try again with dark and light swapped (light-on-dark codes).
  bool try_inverted = true;
  /// Also try symbol sizes one version up and down when the estimated one fails (v < 7).
  bool try_neighbour_versions = true;
  /// When the centre-ninth sampling of the binary image fails and modules are under 8 px, read
  /// the module centres from the gray image against the code's own finder levels (with threshold
  /// and grid-shift retries on symbols up to version 10).
  bool try_gray_sampling = true;
  /// When the grid from the fitted edges fails on a symbol below version 7, try the affine grid
  /// through the three finder centres (small symbols' edges are the least certain part).
  bool try_finder_affine = true;
  /// When a pass decodes nothing, read a symbol with one finder broken (a logo, a texture) from
  /// the other two, the third placed where a square symbol puts it. Its grid leans on that
  /// guess, so a camera whose codes give a pose does without it (see forPose).
  bool try_inferred_finder = true;
  /// A grid whose fixed modules (finders, separators, timing) agree with the standard less than
  /// this share gets no retries (gray levels, thresholds, shifts): it is on the wrong modules, and
  /// retries there cost time and cannot pay off. 0 retries every grid. Typical 0.7.
  double min_pattern_agreement = 0.7;
  /// An image of more pixels than this is read first from a copy of half its width and height
  /// (2×2 pixels averaged: a quarter of the work), and one of more than four times this from a
  /// quarter-size copy before that, as the strongest decoders do with large images; a larger
  /// copy, and last the full image, is read only when a copy gives no code, or leaves a
  /// code-like triple unread. 0 reads every image at full size (a camera whose codes give a pose
  /// needs them at their finest: see forPose). Typical 160000 (400×400).
  int downscale_above_px = 160000;
  /// Triples that read no code, tried per image over all passes at most: bounds the work a frame
  /// of clutter can cost a real-time loop. A triple that reads a code costs nothing from it, so a
  /// picture of hundreds of codes is read whole. A count, not a time, so results do not depend
  /// on machine load. Typical 64.
  int max_total_triples = 64;
  /// Triples that read no code, tried per pass at most (each costs edges + correction +
  /// sampling). Typical 48.
  int max_triples = 48;
  /// The time an image may take, ms: past it no further triple is tried (what was read is
  /// kept). The bound for pictures of very many codes or of endless clutter; it makes results
  /// depend on the machine's speed, so tests that count codes set 0 (no limit). Typical 1000.
  double time_budget_ms = 1000;
};

const ParamGroup<RetryParams>& retryParamGroup();

struct QrPipelineParams {
  BinarizeParams binarize;
  FinderScanParams finder;
  PostureParams posture;
  EdgeParams edges;
  CorrectionParams correction;
  RevisionParams revision;
  SamplingParams sampling;
  RetryParams retry;
};

/// The same settings for a camera whose codes give a pose (the ceiling camera): every frame read
/// at full size, every decoded small code's grid fitted to its module edges, and the modules
/// sampled over their central ninth (3 × 3 points), since the pose needs the codes' geometry at
/// its finest and a blurred frame's modules read most steadily so.
QrPipelineParams forPose(QrPipelineParams params);

/// The paper's settings: mean threshold, bilinear correction from the four corners, linear
/// revision, centre-ninth sampling, a single pass.
QrPipelineParams paperParams();

struct StageTimes {
  double binarize_ms = 0, finder_ms = 0, posture_ms = 0, edges_ms = 0, correction_ms = 0,
         revision_ms = 0, sampling_ms = 0, decode_ms = 0;
};

/// Everything known about one triple the runner tried.
struct CodeTrace {
  CodePosture posture;
  EdgesOutput edges;
  CorrectionOutput correction;
  RevisionOutput revision;
  SamplingOutput sampling;
  qr::QrDecodeResult decode;
  std::vector<int> dims_tried;
  /// How the decoded reading was made ("edge grid of 29 modules, gray, grid shifted at 50 %"),
  /// and how many readings reached the decoder in all: which retries pay off, for tuning their
  /// order.
  std::string read_by;
  int readings = 0;
};

struct PassTrace {
  ThresholdMethod method = ThresholdMethod::kAdaptive;
  bool inverted = false;
  BinarizeOutput binarize;
  FinderScanOutput finders;
  PostureOutput postures;
  std::vector<CodeTrace> codes;
  StageTimes times;
};

/// A decoded symbol as every backend reports it.
struct DecodedSymbol {
  std::string text;                      // UTF-8
  std::array<cv::Point2f, 4> corners{};  // image px: top-left, top-right, bottom-right, bottom-left
  /// Centres of the finder patterns (top-left, top-right, bottom-left of the symbol), image px;
  /// the best-measured points of a code (zero for backends that do not report them).
  std::array<cv::Point2f, 3> finder_centres{};
  /// The corners come from an affine grid through the finder centres (extrapolated, less exact).
  bool corners_extrapolated = false;
  int version = 0;
  std::string ec_level;  // "L", "M", "Q", "H"; empty when the backend won't say
  int mask = -1;
  double orientation_deg = 0;  // see CodePosture::orientation_deg
  int corrected = -1;          // RS-corrected codewords; −1 when unknown
  qr::StructuredAppend structured_append;
  bool mirrored = false;
};

/// Where a decoded symbol was read: the pass and the finder triple's attempt within it.
struct CodeRef {
  size_t pass = 0, code = 0;
};

struct PipelineTrace {
  std::vector<PassTrace> passes;
  std::vector<DecodedSymbol> decoded;
  std::vector<CodeRef> decoded_from;  // per decoded symbol
  double total_ms = 0;
  /// Image px per px of the passes' geometry (hits, candidates, edges, binary images): 2 when the
  /// passes ran on the half-size copy, 4 on the quarter-size one. The decoded symbols are always
  /// in image px.
  double pass_scale = 1;
  /// Time spent on the reduced copies when they read nothing and the full image was read after.
  double half_size_ms = 0;
  /// Plausible triples were left untried (the triple budget ran out, or their posture scored
  /// too poorly for the half-size copy).
  bool triples_left = false;
  /// The first failure reason met, for "why did nothing decode".
  std::string failure;

  /// The attempt decoded symbol k came from; nullptr when k or its reference is out of range.
  const CodeTrace* decodedCode(size_t k) const {
    if (k >= decoded_from.size()) return nullptr;
    const CodeRef& r = decoded_from[k];
    if (r.pass >= passes.size() || r.code >= passes[r.pass].codes.size()) return nullptr;
    return &passes[r.pass].codes[r.code];
  }
};

/// Runs the pipeline on an 8-bit gray image. `want_images` adds what only a display needs: the
/// rectified images and, for the adaptive threshold, the histogram. The binary images are kept
/// always (they are reference counted, not copied).
PipelineTrace runQrPipeline(const cv::Mat& gray, const QrPipelineParams& params,
                            bool want_images = false);
/// The same, with the passes and rounds in `order` instead of defaultPassOrder() (for tuning
/// the order, and for the tests that check it is obeyed).
PipelineTrace runQrPipeline(const cv::Mat& gray, const QrPipelineParams& params,
                            const PassOrder& order, bool want_images = false);

}  // namespace waymark::vision
