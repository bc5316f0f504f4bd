#include "testkit/corpus.h"

#include <sys/stat.h>

namespace waymark::testkit {

std::string sharedDir() {
  return WAYMARK_SHARED_DIR;
}

std::string realCorpusDir() {
  const std::string d = sharedDir() + "/corpus/qr-real";
  struct stat st {};
  return stat((d + "/manifest.tsv").c_str(), &st) == 0 ? d : std::string();
}

}  // namespace waymark::testkit
