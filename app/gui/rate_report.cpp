#include "gui/rate_report.h"

#include <QEventLoop>
#include <algorithm>
#include <cstdio>
#include <vector>

#include "gui/display_profiler.h"
#include "gui/main_window.h"
#include "gui/rate_meter.h"
#include "reachlab/pipeline/evaluation/statistics.h"

namespace reachlab::app {
namespace {

// Waits (running the event loop) until the window's pipeline ends, fails or is stopped.
void waitForTheEnd(MainWindow& window) {
  QEventLoop loop;
  const auto connection =
      QObject::connect(&window.controller(), &PipelineController::runnerEvent, &loop,
                       [&loop](const pipeline::RunnerEvent& event) {
                         using Kind = pipeline::RunnerEvent::Kind;
                         if (event.kind == Kind::EndOfStream || event.kind == Kind::SourceError ||
                             event.kind == Kind::ProcessingError || event.kind == Kind::Stopped)
                           loop.quit();
                       });
  loop.exec();
  QObject::disconnect(connection);
}

struct Rates {
  std::vector<double> headless_fps, gui_fps, ratios;
};

bool headlessRound(const RateReportOptions& o, const ik::Scene& scene, int round, Rates& rates) {
  const HeadlessRun run = runHeadless(o.request, scene, o.frames);
  std::printf("round %d headless: %lld frames, %.1f frames/s, worker %.2f ms CPU/frame\n", round,
              static_cast<long long>(run.frames), run.fps, run.cpu_ms_per_frame);
  rates.headless_fps.push_back(run.fps);
  return run.frames == o.frames;
}

bool guiRound(MainWindow& window, const RateReportOptions& o, int round, Rates& rates) {
  if (!window.openSource(o.request, o.frames)) return false;
  waitForTheEnd(window);
  const PipelineController& c = window.controller();
  // Everything but the worker (GUI thread, rasteriser threads, Qt's helpers), from the
  // worker's first frame to its last.
  const double display_cpu_ms = c.displayCpuMs();
  const double span_s = c.publishedRate() > 0 ? (c.framesPublished() - 1) / c.publishedRate() : 0.0;
  // frames shown during the run, not counting the last one flushed at its end
  const std::int64_t shown = std::max<std::int64_t>(0, c.framesShown() - 1);
  std::printf(
      "round %d with GUI: %lld frames, %.1f frames/s, worker %.2f ms CPU/frame; display %lld frames "
      "(%.1f/s), %.0f %% of a core, %.1f ms wall per shown frame\n",
      round, static_cast<long long>(c.framesPublished()), c.publishedRate(), c.workerCpuMsPerFrame(),
      static_cast<long long>(shown), span_s > 0 ? shown / span_s : 0.0,
      span_s > 0 ? display_cpu_ms / (10.0 * span_s) : 0.0, c.displayCostMs());
  rates.gui_fps.push_back(c.publishedRate());
  return c.framesPublished() == o.frames;
}

}  // namespace

int reportRate(MainWindow& window, const RateReportOptions& options) {
  RateReportOptions o = options;
  o.request.real_time = false;
  const ik::Scene scene = window.scene();
  Rates rates;
  for (int round = 1; round <= o.rounds; ++round) {
    const bool ok = round % 2 ? headlessRound(o, scene, round, rates) && guiRound(window, o, round, rates)
                              : guiRound(window, o, round, rates) && headlessRound(o, scene, round, rates);
    if (!ok) {
      std::fprintf(stderr, "round %d did not process %lld frames\n", round, static_cast<long long>(o.frames));
      return 1;
    }
    rates.ratios.push_back(rates.headless_fps.back() > 0 ? rates.gui_fps.back() / rates.headless_fps.back()
                                                         : 0.0);
    std::fflush(stdout);
  }
  // What one displayed frame costs, with the worker idle (all threads of the process).
  DisplayProfiler profiler(window);
  std::printf("display: %.1f ms CPU per shown frame (the last frame shown 30 times, worker idle)\n",
              profiler.cpuMsPerShownFrame(30));
  for (const auto& [view, ms] : profiler.cpuMsPerView(30))
    std::printf("display: %.1f ms CPU per render of one %s view\n", ms, view.c_str());
  std::printf(
      "rate %s, %lld frames x %d rounds: headless %.1f frames/s, with GUI %.1f frames/s (medians); "
      "GUI/headless %.0f %% (median of the rounds' ratios)\n",
      o.name.c_str(), static_cast<long long>(o.frames), o.rounds, pipeline::medianOf(rates.headless_fps),
      pipeline::medianOf(rates.gui_fps), 100.0 * pipeline::medianOf(rates.ratios));
  return 0;
}

}  // namespace reachlab::app
