// The live FramePipeline on a synthetic source's rig and true skeleton (tests of vision with the
// solvers' elbows fed back), built the way every site builds it.
#pragma once

#include <memory>

#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/performer/synthetic_source.h"

namespace reachlab::testing {

inline std::unique_ptr<pipeline::FramePipeline> livePipeline(const pipeline::SyntheticSource& source,
                                                             const pipeline::PipelineSettings& settings) {
  pipeline::PipelineSpec spec;
  spec.calibration = source.rig();
  spec.skeleton = source.trueSkeleton();
  spec.settings = settings;
  return pipeline::buildFramePipeline(spec).pipeline;
}

}  // namespace reachlab::testing
