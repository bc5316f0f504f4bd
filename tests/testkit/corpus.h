#pragma once

#include <string>

namespace waymark::testkit {

/// ../shared beside the source tree (read-only in CI).
std::string sharedDir();
/// The real-photo corpus, or "" when it is not there.
std::string realCorpusDir();

}  // namespace waymark::testkit
