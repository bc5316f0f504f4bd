// waymark-cli recover IN OUT: a recording cut short (killed, a power cut, a full disk) rewritten
// as a whole, indexed MCAP (core/record/recover.h), so that the tools that read by the index find
// every message of every complete chunk.
#include <cstdio>
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "record/recover.h"

namespace waymark::cli {

int runRecover(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string in, out;
  while (!a.done() && a.error.empty()) {
    if (in.empty())
      a.file(in);
    else if (out.empty())
      a.file(out);
    else
      a.error = "unknown argument " + a.peek();
  }
  if (a.error.empty() && (in.empty() || out.empty())) a.error = "IN and OUT are required";
  if (!a.error.empty()) {
    std::cerr << "waymark-cli recover: " << a.error << "\n";
    return kExitUsage;
  }
  rec::RecoverReport r;
  const Status st = rec::recoverMcap(in, out, r);
  for (const std::string& p : r.problems) std::printf("problem:   %s\n", p.c_str());
  if (!st) {
    std::cerr << "waymark-cli recover: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  std::printf("recovered %s into %s: %llu messages from %llu complete chunk(s)%s", in.c_str(),
              out.c_str(), static_cast<unsigned long long>(r.messages),
              static_cast<unsigned long long>(r.chunks_in),
              r.was_indexed ? "; the input had its index already" : "");
  if (r.lost_bytes > 0)
    std::printf("; the last %llu bytes (an unfinished chunk) are lost",
                static_cast<unsigned long long>(r.lost_bytes));
  std::printf("\n");
  return kExitOk;
}

}  // namespace waymark::cli
