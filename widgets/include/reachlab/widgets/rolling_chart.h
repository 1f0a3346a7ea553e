// A live line chart (VTK charts: vtkChartXY in a vtkContextView) of the last N samples of a
// few series, e.g. each solver's wrist error or solve time per frame. NaN leaves a gap.
#pragma once

#include <QWidget>
#include <memory>
#include <string>
#include <vector>

#include "reachlab/widgets/palette.h"

namespace reachlab::widgets {

struct ChartSeries {
  std::string name;
  Rgb colour;
};

class RollingChart : public QWidget {
  Q_OBJECT
 public:
  RollingChart(const QString& title, const QString& x_label, const QString& y_label,
               const std::vector<ChartSeries>& series, int window_samples = 300, QWidget* parent = nullptr);
  ~RollingChart() override;

  // One sample: x (e.g. frame index) and one value per series (NaN: no value).
  void append(double x, const std::vector<double>& values);
  void clear();
  void render();
  int sampleCount() const;
  int seriesCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace reachlab::widgets
