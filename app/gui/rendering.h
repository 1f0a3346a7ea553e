// Rendering set-up that depends on the machine's OpenGL: call before any VTK view exists.
#pragma once

#include <string>

namespace reachlab::app {

// The OpenGL renderer's name (GL_RENDERER) of a context in the default surface format, e.g.
// "llvmpipe (LLVM 15.0.6, 256 bits)"; empty when no context can be made.
std::string openGlRenderer();

// True for Mesa's software rasterisers (llvmpipe, softpipe, swrast): no GPU, e.g. under Xvfb.
bool isSoftwareRenderer(const std::string& renderer);

// On a software rasteriser, VTK's default 8x multisampling of every view roughly doubles
// the CPU time a displayed frame takes (measured: about 215 -> 105 ms for the whole main
// window under Xvfb), time taken from the pipeline worker on a small machine: turns it off
// there. Idempotent; returns whether it did.
bool configureRenderingForThisMachine();

}  // namespace reachlab::app
