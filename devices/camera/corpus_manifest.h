// Reads a test corpus in the format of shared/corpus/qr-real/manifest.tsv: a header row, then one
// row per image with (image, expected, n_codes, match, …), paths relative to the manifest folder.
// An image of several codes has their texts one per line in its expected file (match "lines", or
// n_codes above 1 and as many lines). A folder without manifest.tsv may have manifest.jsonl
// instead: one JSON object per image, {"image": PATH, "codes": [{"text": T, "corners": [[x, y],
// ×4]}, …]} (corners optional, TL TR BR BL in image px), as `waymark-cli sheet` writes it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/status.h"

namespace waymark::dev {

struct CorpusItem {
  std::string image_path;     // absolute or relative to the working folder
  std::string image_name;     // as written in the manifest
  std::string expected_text;  // the payload, trailing CR/LF trimmed
  int n_codes = 1;
  bool substring = false;  // match = substring (a structured-append part)
  /// Every code's text (n_codes of them): the lines of a multi-code image, else expected_text
  /// n_codes times.
  std::vector<std::string> texts;
  /// Every code's corners when the manifest gives them (the JSON rows), in texts' order.
  std::vector<std::array<cv::Point2f, 4>> corners;
};

/// One decoder's reading of one image against what it holds: each code's text matched once. A text
/// read again, or read where no code is expected (when the corners are known), is an extra, not a
/// misread: a code the labels leave out, or the same code found twice.
struct CodeScore {
  int found = 0, misreads = 0, extras = 0;
  std::vector<std::string> misread;  // the texts
  std::vector<size_t> missed;        // indices into texts
};

CodeScore scoreCodes(const CorpusItem& item, const std::vector<std::string>& texts,
                     const std::vector<std::array<cv::Point2f, 4>>& corners);

Status readCorpusManifest(const std::string& dir, std::vector<CorpusItem>& items);

/// True when `text` is what `item` expects.
bool corpusMatch(const CorpusItem& item, const std::string& text);

}  // namespace waymark::dev
