#pragma once

namespace waymark::cli {

int runDecode(int argc, char** argv, int first);
int runBench(int argc, char** argv, int first);

}  // namespace waymark::cli
