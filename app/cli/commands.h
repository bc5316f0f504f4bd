#pragma once

#include <vector>

#include "loc/pose_from_codes.h"
#include "vision/qr_pipeline.h"

namespace waymark::cli {

int runDecode(int argc, char** argv, int first);
int runBench(int argc, char** argv, int first);
int runLocate(int argc, char** argv, int first);
int runCalibrate(int argc, char** argv, int first);
int runLandmarks(int argc, char** argv, int first);
int runBenchLoc(int argc, char** argv, int first);

/// The decoded codes of a pipeline run as localization observations.
std::vector<loc::CodeObservation> observe(const vision::PipelineTrace& t);

}  // namespace waymark::cli
