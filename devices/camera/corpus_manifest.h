// Reads a test corpus in the format of shared/corpus/qr-real/manifest.tsv: a header row, then one
// row per image with (image, expected, n_codes, match, …), paths relative to the manifest folder.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"

namespace waymark::dev {

struct CorpusItem {
  std::string image_path;     // absolute or relative to the working folder
  std::string image_name;     // as written in the manifest
  std::string expected_text;  // the payload, trailing CR/LF trimmed
  int n_codes = 1;
  bool substring = false;  // match = substring (a structured-append part)
};

Status readCorpusManifest(const std::string& dir, std::vector<CorpusItem>& items);

/// True when `text` is what `item` expects.
bool corpusMatch(const CorpusItem& item, const std::string& text);

}  // namespace waymark::dev
