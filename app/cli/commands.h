#pragma once

namespace waymark::cli {

int runDecode(int argc, char** argv, int first);
int runBench(int argc, char** argv, int first);
int runLocate(int argc, char** argv, int first);
int runCalibrate(int argc, char** argv, int first);
int runLandmarks(int argc, char** argv, int first);
int runBenchLoc(int argc, char** argv, int first);
int runNavigate(int argc, char** argv, int first);
int runBenchNav(int argc, char** argv, int first);
int runMap(int argc, char** argv, int first);
int runExperiment(int argc, char** argv, int first);
int runRecord(int argc, char** argv, int first);
int runInfo(int argc, char** argv, int first);
int runBenchRecord(int argc, char** argv, int first);
int runRecover(int argc, char** argv, int first);
int runReplay(int argc, char** argv, int first);
int runSurvey(int argc, char** argv, int first);
int runBenchMapCheck(int argc, char** argv, int first);
int runSheet(int argc, char** argv, int first);

}  // namespace waymark::cli
